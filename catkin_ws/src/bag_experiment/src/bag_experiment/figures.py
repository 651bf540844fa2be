"""One picture per pick, like the paper's Fig. 12: the colour image, the ranked
candidates (small dots, best brighter), the chosen grasp as the 50 mm cup's footprint
with its approach axis, and the outcome."""
import cv2
import numpy as np

CUP_RADIUS = 0.025


def _project(cam, points):
    px, depth = cam.project(np.asarray(points, dtype=float).reshape(-1, 3))
    return px, depth


def draw_pick(rgb, cam, strategy, candidates, pose, success, cause, path):
    img = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2BGR)
    if candidates:
        px, _ = _project(cam, [[c.position.x, c.position.y, c.position.z] for c in candidates])
        for rank, (u, v) in enumerate(px[::-1]):
            shade = int(80 + 175 * (1 - (len(px) - 1 - rank) / max(1, len(px) - 1)))
            cv2.circle(img, (int(round(u)), int(round(v))), 3, (0, shade, shade), -1)
    colour = (60, 200, 60) if success else (40, 40, 230)
    if pose is not None:
        p = np.array([pose.pose.position.x, pose.pose.position.y, pose.pose.position.z])
        q = pose.pose.orientation
        # Tool +z (into the surface) from the quaternion; draw the normal (-z) outward.
        z_axis = np.array([2 * (q.x * q.z + q.y * q.w), 2 * (q.y * q.z - q.x * q.w), 1 - 2 * (q.x * q.x + q.y * q.y)])
        (u, v), depth = [a[0] for a in _project(cam, p)]
        radius = max(2, int(round(cam.fx * CUP_RADIUS / max(depth, 1e-3))))
        cv2.circle(img, (int(round(u)), int(round(v))), radius, colour, 2)
        (u2, v2), _ = [a[0] for a in _project(cam, p - 0.06 * z_axis)]
        cv2.arrowedLine(img, (int(round(u)), int(round(v))), (int(round(u2)), int(round(v2))), colour, 2, tipLength=0.25)
    label = f"{strategy}: {'success' if success else 'fail (' + (cause or '?') + ')'}"
    cv2.rectangle(img, (0, 0), (12 + 11 * len(label), 30), (0, 0, 0), -1)
    cv2.putText(img, label, (6, 21), cv2.FONT_HERSHEY_SIMPLEX, 0.6, colour, 2, cv2.LINE_AA)
    cv2.imwrite(str(path), img)
