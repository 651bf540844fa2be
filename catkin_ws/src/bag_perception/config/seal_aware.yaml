# seal_aware on single frames. It reads every above-table voxel, not the paper's nearest
# 25 %: the footprint, outline and body tests need the whole bag and its flange.
strategy: seal_aware
keep_nearest_fraction: 1.0
# Body and outline measured from each cloud, not from a bag's expected shape (README,
# "Graspable area"): the body is the cells rising half the cluster's own relief (top less
# flange level) above its flange level, whatever the dome height; the footprint keeps 2
# pixel footprints at the cluster's depth (where a depth silhouette lies, +-1 px) beyond
# the half cell the outline distances already fall short.
seal_body_fraction: 0.5
seal_edge_pixels: 2.0
