<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>Shotpaint</name>
  <description>Paint material regions on meshes and CAD parts, get smooth boundary curves and split the part into bodies for multi-shot injection molding.</description>
  <version>0.1.0</version>
  <date>2026-12-13</date>
  <maintainer email="shotpaint@example.invalid">Shotpaint developers</maintainer>
  <license>UNLICENSED</license>
  <freecadmin>0.20.0</freecadmin>
  <content>
    <workbench>
      <name>Shotpaint</name>
      <classname>ShotpaintWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>icons/Shotpaint.svg</icon>
      <freecadmin>0.20.0</freecadmin>
    </workbench>
  </content>
</package>
