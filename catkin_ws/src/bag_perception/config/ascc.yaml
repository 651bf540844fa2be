# Average Surface Curvature Change (paper eq. 10-11) on the paper's preprocessing.
label: ASCC
group: paper
order: 4
seal_attempts: 1
reads: shared
strategy: ascc
