<?xml version="1.0"?>
<!-- GENERATED FILE: do not edit by hand (ptetc_fdm.aircraft.jsbsim_xml.render_init_xml).
     Initial state of scripts/ptetc_uav_doublet.xml. -->
<initialize name="doublet_init">
  <latitude unit="DEG">0</latitude>
  <longitude unit="DEG">0</longitude>
  <altitudeMSL unit="FT">328.0839895013123</altitudeMSL>
  <ubody unit="FT/SEC">131.0695538057743</ubody>
  <vbody unit="FT/SEC">0</vbody>
  <wbody unit="FT/SEC">6.561679790026246</wbody>
  <phi unit="DEG">0</phi>
  <theta unit="DEG">2.0</theta>
  <psi unit="DEG">0</psi>
</initialize>
