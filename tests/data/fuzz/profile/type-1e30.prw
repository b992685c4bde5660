header.begin
 type = 1e30
header.end
