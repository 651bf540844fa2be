# seal_aware on five frames of a static view fused per pixel (median depth), which beats
# down the D435's depth noise on the rim checks.
strategy: seal_aware
keep_nearest_fraction: 1.0
fusion_frames: 5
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
# rocking under the push. Dev seeds (seal_aware_check --tilt 20, 5 frames, 3 attempts):
# 16 of 24 with a 15 deg turn, 24 of 24 without; at 30 deg 14 and 15 of 24.
seal_max_approach_tilt: 0.0
