<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>org.mcastudio.MCAStudio</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>BSD-3-Clause</project_license>
  <name>MCA Studio</name>
  <summary>Simulate high-rate impact and penetration with movable cellular automata</summary>
  <developer_name>The MCA Studio developers</developer_name>
  <description>
    <p>
      MCA Studio simulates solids under high-rate loading with the Movable Cellular Automaton
      method: a body is a lattice of discs whose pairs are linked or unlinked, so that cracks,
      fragments and contacts need no remeshing.
    </p>
    <p>Features:</p>
    <ul>
      <li>Scenes of a long rod penetrating plates, a specimen in compression and a chain of
      automata under a shock, edited in forms with their defaults and allowed ranges</li>
      <li>A live view of the run coloured by pressure, von Mises stress, velocity or damage,
      with time series plots and the key results</li>
      <li>Results files that ParaView and OVITO open, and a replay of earlier runs</li>
      <li>The command-line solver mca for batch runs, validation and benchmarks</li>
    </ul>
  </description>
  <launchable type="desktop-id">org.mcastudio.MCAStudio.desktop</launchable>
  <categories>
    <category>Science</category>
    <category>Physics</category>
    <category>Engineering</category>
  </categories>
  <provides>
    <binary>mca-studio</binary>
    <binary>mca</binary>
  </provides>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-17">
      <description>
        <p>The first release with a Debian package.</p>
      </description>
    </release>
  </releases>
</component>
