"""The total attitude error of quaternion arrays, written again here (not the module's) so that
the tests check the module's errors against an independent formula."""

import numpy as np


def total_error_rad(q_est, q_ref):
    """2 atan2(|v|, |w|) of q_est * conj(q_ref), row by row; rows are w, x, y, z."""
    w1, x1, y1, z1 = q_est.T
    w2, x2, y2, z2 = q_ref.T
    x2, y2, z2 = -x2, -y2, -z2
    w = w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2
    x = w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2
    y = w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2
    z = w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2
    return 2.0 * np.arctan2(np.sqrt(x * x + y * y + z * z), np.abs(w))
