<?xml version="1.0"?>
<world name="w">
  <link name="base"/>
</world>
