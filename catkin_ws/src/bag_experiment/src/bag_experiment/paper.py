"""The paper's published Table 2 (success rates in %, 12 trials per tilt cell, 10 random):
printed beside our measurements, and the target of `make calibrate`'s system
identification (dev seeds, free parameters inside their declared ranges only)."""

COLUMNS = [("0", "small"), ("0", "big"), ("10", "small"), ("10", "big"), ("20", "small"), ("20", "big"),
           ("30", "small"), ("30", "big"), ("random", "small"), ("random", "big")]

TABLE2 = {
    "yolo_box": [75.0, 75.0, 100.0, 91.7, 91.7, 75.0, 91.6, 91.7, 80.0, 80.0, 85.2],
    "normal_error": [83.3, 91.7, 66.7, 91.7, 100.0, 83.3, 83.3, 100.0, 80.0, 70.0, 85.0],
    "z_error": [100.0, 100.0, 91.7, 100.0, 66.7, 66.7, 83.3, 58.3, 70.0, 70.0, 80.1],
    "ascc": [75.0, 100.0, 66.7, 100.0, 75.0, 100.0, 83.3, 100.0, 80.0, 70.0, 85.0],
}


def paper_rate_by_size(strategy, size):
    """The paper's success rate (%) of `strategy` on one bag size, pooled over its 58 trials
    per size (4 tilt cells of 12, one random cell of 10), as its Fig. 11 shows it."""
    k = n = 0.0
    for (tilt, sz), rate in zip(COLUMNS, TABLE2[strategy]):
        if sz == size:
            trials = 10 if tilt == "random" else 12
            k += rate / 100.0 * trials
            n += trials
    return 100.0 * k / n
