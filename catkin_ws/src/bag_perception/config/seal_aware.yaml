# seal_aware on single frames. It reads every above-table voxel, not the paper's nearest
# 25 %: the footprint, outline and body tests need the whole bag and its flange.
label: SA
group: beyond
order: 5
seal_attempts: 1
reads: shared
strategy: seal_aware
keep_nearest_fraction: 1.0
