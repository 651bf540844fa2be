# seal_aware on single frames. It reads every above-table voxel, not the paper's nearest
# 25 %: the footprint, outline and body tests need the whole bag and its flange.
label: SA
group: beyond
order: 5
seal_attempts: 1
reads: shared
strategy: seal_aware
keep_nearest_fraction: 1.0
# Body and outline measured from each cloud, not from a bag's expected shape (README,
# "Graspable area"): the body is the cells rising half the cluster's own relief (top less
# flange level) above its flange level, whatever the dome height; the footprint keeps 2
# pixel footprints at the cluster's depth (where a depth silhouette lies, +-1 px) beyond
# the half cell the outline distances already fall short.
seal_body_fraction: 0.5
seal_edge_pixels: 2.0
# The approach along the rim plane's normal, not turned toward the table normal: the
# cup's spring push tangential to the support is held by the platform's stop, but a cup
# already turned off the surface has less of its angular tolerance left for the bag's
# rocking under the push. Dev seeds (seal_aware_check --tilt 20 and --tilt 30, 5 frames,
# 3 attempts): 24 of 24 with a 15 deg turn and without, at both tilts.
seal_max_approach_tilt: 0.0
