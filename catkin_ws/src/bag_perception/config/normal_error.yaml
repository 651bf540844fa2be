# Normal Error (paper eq. 7) on the paper's preprocessing: the core defaults are the paper's.
label: NE
group: paper
order: 2
seal_attempts: 1
reads: shared
strategy: normal_error
