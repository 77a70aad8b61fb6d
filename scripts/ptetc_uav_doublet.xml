<?xml version="1.0"?>
<!-- GENERATED FILE: do not edit by hand (ptetc_fdm.aircraft.jsbsim_xml.render_doublet_script).
     Run it with the jsbsim front end from the project root at 1000 Hz, see the
     command in <description> and docs/jsbsim.md: without the simulation-rate
     option the front end flies at 120 Hz, where the Table 1 aircraft is
     numerically unstable. Writes ptetc_uav_doublet.csv to the output path. -->
<runscript name="ptetc_uav elevator doublet">
  <description>ptetc_uav: 700.0 N thrust, elevator doublet of +-0.05 rad about -0.05 rad with 0.1 s ramps, 10 s at 1 ms. Run: jsbsim --root . --simulation-rate 1000 --outputpath /tmp scripts/ptetc_uav_doublet.xml</description>
  <use aircraft="ptetc_uav" initialize="doublet_init"/>
  <output name="ptetc_uav_doublet.csv" type="CSV" rate="100">
    <property>simulation/sim-time-sec</property>
    <property>velocities/vt-fps</property>
    <property>velocities/u-fps</property>
    <property>velocities/v-fps</property>
    <property>velocities/w-fps</property>
    <property>attitude/phi-rad</property>
    <property>attitude/theta-rad</property>
    <property>attitude/psi-rad</property>
    <property>velocities/p-rad_sec</property>
    <property>velocities/q-rad_sec</property>
    <property>velocities/r-rad_sec</property>
    <property>position/h-sl-ft</property>
    <property>aero/alpha-rad</property>
    <property>aero/beta-rad</property>
    <property>ptetc/thrust-N</property>
    <property>ptetc/elevator-rad</property>
  </output>
  <run start="0" end="10" dt="0.001">
    <property value="700.0">ptetc/thrust-N</property>
    <property value="-0.05">ptetc/elevator-rad</property>
    <!-- the table's rho = 1.29 kg/m^3 in slug/ft^3 -->
    <property value="0.002503013228253834">atmosphere/override/density</property>
    <event name="elevator doublet: nose up">
      <condition>simulation/sim-time-sec ge 2.0</condition>
      <set name="ptetc/elevator-rad" value="-0.1" action="FG_RAMP" tc="0.1"/>
    </event>
    <event name="elevator doublet: nose down">
      <condition>simulation/sim-time-sec ge 3.0</condition>
      <set name="ptetc/elevator-rad" value="0.0" action="FG_RAMP" tc="0.1"/>
    </event>
    <event name="elevator back to trim">
      <condition>simulation/sim-time-sec ge 4.0</condition>
      <set name="ptetc/elevator-rad" value="-0.05" action="FG_RAMP" tc="0.1"/>
    </event>
    <event name="final state">
      <condition>simulation/sim-time-sec ge 9.9995</condition>
      <notify>
        <property>velocities/vt-fps</property>
        <property>attitude/theta-rad</property>
        <property>velocities/q-rad_sec</property>
        <property>position/h-sl-ft</property>
      </notify>
    </event>
  </run>
</runscript>
