<?xml version="1.0"?>
<package format="2">
  <name>incapability</name>
  <version>0.1.0</version>
  <description>PR2-like robot and incompletable task scenes.</description>
  <maintainer email="incapability@example.org">incapability</maintainer>
  <license>BSD-3-Clause</license>
</package>
