# Ground truth of a bag_sim scene: the spec from which bag_sim rebuilds the exact meshes
# (bag_sim.scene.build_scene(json.loads(spec_json)) is deterministic). Published latched
# by bag_sim tools; bag_sim's oracle_node serves check_grasp for the latest one.
std_msgs/Header header
string scene_id        # unique id of the scene (e.g. "big_t20_o90_s0003")
string spec_json       # bag_sim scene spec as JSON
