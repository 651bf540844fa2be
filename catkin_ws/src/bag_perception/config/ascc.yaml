# Average Surface Curvature Change (paper eq. 10-11) on the paper's preprocessing.
strategy: ascc
