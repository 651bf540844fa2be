"""The paper's published Table 2 (success rates in %, 12 trials per tilt cell, 10 random),
kept only to print beside our measurements. Nothing in the simulator is fitted to it."""

COLUMNS = [("0", "small"), ("0", "big"), ("10", "small"), ("10", "big"), ("20", "small"), ("20", "big"),
           ("30", "small"), ("30", "big"), ("random", "small"), ("random", "big")]

TABLE2 = {
    "yolo_box": [75.0, 75.0, 100.0, 91.7, 91.7, 75.0, 91.6, 91.7, 80.0, 80.0, 85.2],
    "normal_error": [83.3, 91.7, 66.7, 91.7, 100.0, 83.3, 83.3, 100.0, 80.0, 70.0, 85.0],
    "z_error": [100.0, 100.0, 91.7, 100.0, 66.7, 66.7, 83.3, 58.3, 70.0, 70.0, 80.1],
    "ascc": [75.0, 100.0, 66.7, 100.0, 75.0, 100.0, 83.3, 100.0, 80.0, 70.0, 85.0],
}
