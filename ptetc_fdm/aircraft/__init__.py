"""The aircraft: coefficient table -> parameters (params), eq. 1-8 (model), the JSBSim XML (jsbsim_xml)."""
