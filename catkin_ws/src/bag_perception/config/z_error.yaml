# Z-Error (paper eq. 9, reference = the table normal) on the paper's preprocessing.
strategy: z_error
