# seal_aware on five frames of a static view fused per pixel (median depth), which beats
# down the D435's depth noise on the rim checks. Fused frames need a Preprocess of its own.
label: SA+FU
group: beyond
order: 7
seal_attempts: 1
reads: own
strategy: seal_aware
keep_nearest_fraction: 1.0
fusion_frames: 5
# The seal rules as seal_aware.yaml sets them (its comments say why).
seal_body_fraction: 0.5
seal_edge_pixels: 2.0
seal_max_approach_tilt: 0.0
