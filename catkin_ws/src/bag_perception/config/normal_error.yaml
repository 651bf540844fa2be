# Normal Error (paper eq. 7) on the paper's preprocessing: the core defaults are the paper's.
strategy: normal_error
