# The bagpick session: every node the system starts, in start order, one `rosrun` line each
# after `roscore` (no roslaunch). bagpick_session.description expands it; bag_experiment's
# session launcher, bag_perception's stream bench, the system rostests and the top README's
# session (scripts/session_readme.py) all start or show what it expands to.
#
# A node is one of
#   run: [PACKAGE, EXECUTABLE]        a node: `rosrun PACKAGE EXECUTABLE`
#   manager: true                     a nodelet manager: `rosrun nodelet nodelet manager __name:=NAME`
#   nodelet: TYPE, manager: NAME      a nodelet loaded into manager NAME: `... load TYPE NAME __name:=NAME`
# with, optionally, ns (`__ns:=`), params (`_key:=value`, in order), remaps (`from:=to`; one
# whose target is what `from` resolves to anyway is left out), note (its README comment) and
# when (a condition on the methods, below).
#
# per_method: nodes written once per perception unit. Methods whose parameters, inputs and
# fused frame count are the same share a unit (a method with more seal attempts re-ranks the
# same nodelet's candidates); the unit takes its name, path and label from its first method.
# In them: {name} {path} {slug} (the label in lower case, `+` as `_`), {preprocess} (the
# Preprocess node it reads) and {inputs} (the namespace of the bag cloud and table it reads).
# scene_params: true appends the caller's parameters for the scene (the experiment's bag
# priors) after the template's.
#
# Conditions: own_preprocess (the unit reads a Preprocess of its own: `reads` is not shared),
# any_reads_shared (a unit reads the shared Preprocess), any_takes_boxes (a method's strategy
# is one of takes_boxes). A strategy of reads_camera_cloud reads the camera's organized cloud
# and the detector's boxes, no Preprocess.
#
# A value "{x}" alone takes x's value (a list stays a list); an empty list drops the key.
# Session-wide values: {time_scale} {oracle_timeout} (given by the caller) and
# {shared_extra_outputs} (below).

# A unit that reads the shared Preprocess but sets one of these keys gets an extra output of
# that Preprocess named after it (the same table fit and voxel grid, its own selection).
shared_extra_output_keys: [keep_nearest_fraction]
takes_boxes: [yolo_box]
reads_camera_cloud: [yolo_box]

nodes:
  - name: oracle
    run: [bag_sim, oracle_node]
    note: "sim only: the seal-and-hold oracle"
  - name: perception_manager
    manager: true
  - name: preprocess
    when: any_reads_shared
    nodelet: bag_perception/Preprocess
    manager: perception_manager
    params: {extra_outputs: "{shared_extra_outputs}"}
  - per_method:
      - name: "preprocess_{slug}"
        when: own_preprocess
        nodelet: bag_perception/Preprocess
        manager: perception_manager
        params: {preset: "{name}"}
      - name: "grasp_{slug}"
        nodelet: bag_perception/Grasp
        manager: perception_manager
        params: {preset: "{name}"}
        scene_params: true
        remaps: {preprocess/bag_cloud: "{inputs}/bag_cloud", preprocess/table: "{inputs}/table"}
  - name: detector
    when: any_takes_boxes
    run: [bag_detector_py, detector_node]
    ns: bag_detector
    remaps: {camera/color/image_raw: /camera/color/image_raw}
  - name: controller
    run: [ur5_suction_control, controller_node]
    ns: ur5
    params: {backend: sim, time_scale: "{time_scale}", oracle_service: /check_grasp, oracle_timeout: "{oracle_timeout}"}
