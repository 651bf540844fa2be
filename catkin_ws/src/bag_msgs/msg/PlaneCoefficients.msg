# Table plane a*x + b*y + c*z + d = 0 with (a,b,c) the unit normal pointing toward the camera.
std_msgs/Header header
float64[4] coefficients
int32 inliers
