# Z-Error (paper eq. 9, reference = the table normal) on the paper's preprocessing.
label: ZE
group: paper
order: 3
seal_attempts: 1
reads: shared
strategy: z_error
