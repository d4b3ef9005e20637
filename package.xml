<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>Harmonic Drive</name>
  <description>Strain wave gears (harmonic drives): the circular spline as the exact conjugate envelope of any flexspline tooth, with meshing figures, plots and exports.</description>
  <version>0.2.0</version>
  <date>2026-12-13</date>
  <maintainer email="maintainers@freecad-harmonic.invalid">freecad-harmonic developers</maintainer>
  <license file="LICENSE">LGPL-2.1-or-later</license>
  <url type="repository" branch="main">https://example.invalid/freecad-harmonic</url>
  <icon>resources/icons/HarmonicDrive.svg</icon>
  <content>
    <workbench>
      <name>Harmonic Drive</name>
      <classname>HarmonicDriveWorkbench</classname>
      <subdirectory>./</subdirectory>
      <freecadmin>0.20.0</freecadmin>
    </workbench>
  </content>
  <depend type="python">numpy</depend>
  <depend type="python">scipy</depend>
  <depend type="python">matplotlib</depend>
  <depend type="python">shapely</depend>
  <depend type="python">ezdxf</depend>
</package>
