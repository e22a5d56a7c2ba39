<?xml version="1.0"?>
<!-- A broken URDF for tests/test_robots.cpp and tests/data/bad_configs/: the <link> of line 4
     is never closed. -->
<robot name="broken">
  <link name="base">
</robot>
