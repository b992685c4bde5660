header.begin
 type = 0.5
header.end
