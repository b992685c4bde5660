  header.begin
    version = 1
    type    = 1   ! wheel
  header.end
  spline.begin
    units.len.f = 1000.
    point.begin
      -30.0  -2.0
      -10.0  -0.5
        0.0   0.0
       20.0   0.6
       30.0  10.0
       35.0  28.0
    point.end
  spline.end
