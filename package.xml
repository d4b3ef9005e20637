<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>Harmonic Drive</name>
  <description>Strain wave gears (harmonic drives): the circular spline as the exact conjugate envelope of any flexspline tooth, checked at every wave-generator angle, as a live parametric solid with ring, cup and hat flexsplines, coning across the face width, meshing figures, plots and exports; the flexspline's FEM stress (Gmsh, CalculiX) checked against thin-ring theory; the drive as an Assembly turning at its ratio.</description>
  <version>0.4.0</version>
  <date>2026-12-15</date>
  <maintainer email="maintainers@freecad-harmonic.org">freecad-harmonic developers</maintainer>
  <author email="maintainers@freecad-harmonic.org">freecad-harmonic developers</author>
  <license file="LICENSE">LGPL-2.1-or-later</license>
  <url type="repository" branch="main">https://github.com/freecad-harmonic/freecad-harmonic</url>
  <url type="bugtracker">https://github.com/freecad-harmonic/freecad-harmonic/issues</url>
  <url type="readme">https://github.com/freecad-harmonic/freecad-harmonic/blob/main/README.md</url>
  <url type="documentation">https://github.com/freecad-harmonic/freecad-harmonic/blob/main/README.md</url>
  <icon>resources/icons/HarmonicDrive.svg</icon>
  <freecadmin>0.20.0</freecadmin>
  <pythonmin>3.8</pythonmin>
  <tag>gears</tag>
  <tag>strain wave gear</tag>
  <tag>harmonic drive</tag>
  <tag>robotics</tag>
  <content>
    <workbench>
      <name>Harmonic Drive</name>
      <classname>HarmonicDriveWorkbench</classname>
      <description>Parametric harmonic drives: circular spline, flexspline (ring, cup, hat) and wave generator</description>
      <subdirectory>./</subdirectory>
      <icon>resources/icons/HarmonicDrive.svg</icon>
      <freecadmin>0.20.0</freecadmin>
    </workbench>
  </content>
  <depend type="python">numpy</depend>
  <depend type="python">scipy</depend>
  <depend type="python">matplotlib</depend>
  <depend type="python">shapely</depend>
  <depend type="python">ezdxf</depend>
  <depend type="python" optional="true">dask</depend>
  <depend type="python" optional="true">distributed</depend>
  <depend type="internal" optional="true">FEM</depend>
  <depend type="internal" optional="true">Assembly</depend>
</package>
