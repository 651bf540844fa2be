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
