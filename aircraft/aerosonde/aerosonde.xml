<?xml version="1.0"?>
<!--
  GENERATED FILE: do not edit by hand. Written by ptetc_fdm.aircraft.jsbsim_xml from
  aircraft/aerosonde/coefficients.yaml (rate_convention nondimensional).
  Regenerate with: python -m ptetc_fdm.aircraft.jsbsim_xml
  Units: JSBSim native (ft, ft^2, slug ft^2, lbs), converted from the SI table
  with the exact foot (0.3048 m) and pound-force (4.4482216152605 N).
-->
<fdm_config name="aerosonde" version="2.0" release="ALPHA">
  <fileheader>
    <author>ptetc_fdm.aircraft.jsbsim_xml</author>
    <description>aerosonde: the linear derivatives of eq. (1), lift and drag tables through stall, an electric motor and propeller driven by a throttle; no ground contacts.</description>
  </fileheader>
  <metrics>
    <wingarea unit="FT2">5.920150729190348</wingarea>
    <wingspan unit="FT">9.499999999999998</wingspan>
    <chord unit="FT">0.6231627296587926</chord>
    <location name="AERORP" unit="IN">
      <x>0</x>
      <y>0</y>
      <z>0</z>
    </location>
    <location name="EYEPOINT" unit="IN">
      <x>0</x>
      <y>0</y>
      <z>0</z>
    </location>
    <location name="VRP" unit="IN">
      <x>0</x>
      <y>0</y>
      <z>0</z>
    </location>
  </metrics>
  <mass_balance negated_crossproduct_inertia="false">
    <!-- J of eq. (4) in slug ft^2: J13 = J31 = -ixz; emptywt = m (11.0 kg) in
         JSBSim's lbs, so that its mass (emptywt / 32.174049) is m exactly. -->
    <ixx unit="SLUG*FT2">0.6080462358641776</ixx>
    <iyy unit="SLUG*FT2">0.8371330394296962</iyy>
    <izz unit="SLUG*FT2">1.2973718205787097</izz>
    <ixy unit="SLUG*FT2">0</ixy>
    <ixz unit="SLUG*FT2">0.08880248277298275</ixz>
    <iyz unit="SLUG*FT2">0</iyz>
    <emptywt unit="LBS">24.250849174672396</emptywt>
    <location name="CG" unit="IN">
      <x>0</x>
      <y>0</y>
      <z>0</z>
    </location>
  </mass_balance>
  <!-- No contact points: the ground never exerts a force. -->
  <ground_reactions/>
  <propulsion>
    <!-- The throttle fcs/throttle-cmd-norm (0..1), written by the plant; the motor voltage is
         maxvolts x throttle. Motor and propeller of the coefficient file's propulsion section. -->
    <engine name="aerosonde motor">
      <brushless_dc_motor name="aerosonde motor">
        <velocityconstant>145.0</velocityconstant>
        <coilresistance unit="OHMS">0.042</coilresistance>
        <noloadcurrent unit="AMPERES">1.5</noloadcurrent>
        <maxvolts unit="VOLTS">44.4</maxvolts>
      </brushless_dc_motor>
      <thruster name="aerosonde propeller">
        <propeller name="aerosonde propeller" version="1.1">
          <ixx unit="KG*M2">0.00215</ixx>
          <diameter unit="M">0.508</diameter>
          <numblades>2</numblades>
          <constspeed>0</constspeed>
          <table name="C_THRUST" type="internal">
            <tableData>
              0.0 0.09357
              0.025 0.0919915625
              0.05 0.09027825
              0.075 0.0884300625
              0.1 0.086447
              0.125 0.0843290625
              0.15 0.08207625
              0.175 0.0796885625
              0.2 0.077166
              0.225 0.0745085625
              0.25 0.07171625000000001
              0.275 0.0687890625
              0.3 0.06572700000000001
              0.325 0.0625300625
              0.35 0.05919825000000001
              0.375 0.0557315625
              0.4 0.052129999999999996
              0.425 0.0483935625
              0.45 0.04452225
              0.475 0.040516062500000005
              0.5 0.036375000000000005
              0.525 0.0320990625
              0.55 0.027688249999999998
              0.575 0.023142562500000005
              0.6 0.018462000000000006
              0.625 0.0136465625
              0.65 0.008696250000000003
              0.675 0.003611062499999998
              0.7 -0.0016089999999999854
              0.725 -0.006963937499999989
              0.75 -0.01245375
              0.775 -0.018078437500000002
              0.8 -0.023838000000000012
              0.825 -0.029732437499999972
              0.85 -0.035761749999999995
              0.875 -0.041925937499999996
              0.9 -0.048225000000000004
              0.925 -0.05465893750000002
              0.95 -0.061227749999999984
              0.975 -0.06793143749999998
              1.0 -0.07476999999999999
              1.025 -0.08174343749999997
              1.05 -0.08885175000000002
              1.075 -0.09609493749999996
              1.1 -0.10347300000000002
              1.125 -0.1109859375
              1.15 -0.11863374999999997
              1.175 -0.12641643749999998
              1.2 -0.134334
            </tableData>
          </table>
          <table name="C_POWER" type="internal">
            <tableData>
              0.0 0.03286105915654924
              0.025 0.03357639980377164
              0.05 0.034161050196604696
              0.075 0.034615010335048414
              0.1 0.034938280219102814
              0.125 0.03513085984876786
              0.15 0.035192749224043585
              0.175 0.03512394834492997
              0.2 0.034924457211427014
              0.225 0.03459427582353473
              0.25 0.0341334041812531
              0.275 0.033541842284582145
              0.3 0.032819590133521856
              0.325 0.03196664772807222
              0.35 0.030983015068233262
              0.375 0.029868692154004964
              0.4 0.028623678985387323
              0.425 0.027247975562380358
              0.45 0.02574158188498405
              0.475 0.024104497953198405
              0.5 0.02233672376702343
              0.525 0.02043825932645912
              0.55 0.018409104631505465
              0.575 0.016249259682162495
              0.6 0.013958724478430176
              0.625 0.011537499020308517
              0.65 0.008985583307797527
              0.675 0.006302977340897204
              0.7 0.003489681119607549
              0.725 0.0005456946439285598
              0.75 -0.002528982086139773
              0.775 -0.0057343490705974555
              0.8 -0.009070406309444454
              0.825 -0.012537153802680777
              0.85 -0.016134591550306453
              0.875 -0.01986271955232146
              0.9 -0.02372153780872581
              0.925 -0.02771104631951948
              0.95 -0.031831245084702496
              0.975 -0.036082134104274854
              1.0 -0.04046371337823653
              1.025 -0.04497598290658753
              1.05 -0.049618942689327906
              1.075 -0.05439259272645757
              1.1 -0.05929693301797665
              1.125 -0.06433196356388496
              1.15 -0.06949768436418266
              1.175 -0.07479409541886971
              1.2 -0.08022119672794606
            </tableData>
          </table>
        </propeller>
        <location unit="IN">
            <x>0</x>
            <y>0</y>
            <z>0</z>
        </location>
        <orient unit="DEG">
          <roll>0</roll>
          <pitch>0</pitch>
          <yaw>0</yaw>
        </orient>
        <sense>1</sense>
        <p_factor>0</p_factor>
      </thruster>
    </engine>
  </propulsion>
  <external_reactions>
    <!-- Inputs (SI), written by the plant. -->
    <property value="0">ptetc/dv-x-mps2</property>
    <property value="0">ptetc/dv-y-mps2</property>
    <property value="0">ptetc/dv-z-mps2</property>
    <property value="0">ptetc/dw-x-radps2</property>
    <property value="0">ptetc/dw-y-radps2</property>
    <property value="0">ptetc/dw-z-radps2</property>
    <force name="disturbance-force-x" frame="BODY">
      <function>
        <description>m d_vx of eq. (1): m/s^2 to lbf (m = 11.0 kg)</description>
        <product>
          <property>ptetc/dv-x-mps2</property>
          <value>2.4728983740968156</value>
        </product>
      </function>
      <location unit="IN">
        <x>0</x>
        <y>0</y>
        <z>0</z>
      </location>
      <direction>
        <x>1</x>
        <y>0</y>
        <z>0</z>
      </direction>
    </force>
    <force name="disturbance-force-y" frame="BODY">
      <function>
        <description>m d_vy of eq. (1): m/s^2 to lbf (m = 11.0 kg)</description>
        <product>
          <property>ptetc/dv-y-mps2</property>
          <value>2.4728983740968156</value>
        </product>
      </function>
      <location unit="IN">
        <x>0</x>
        <y>0</y>
        <z>0</z>
      </location>
      <direction>
        <x>0</x>
        <y>1</y>
        <z>0</z>
      </direction>
    </force>
    <force name="disturbance-force-z" frame="BODY">
      <function>
        <description>m d_vz of eq. (1): m/s^2 to lbf (m = 11.0 kg)</description>
        <product>
          <property>ptetc/dv-z-mps2</property>
          <value>2.4728983740968156</value>
        </product>
      </function>
      <location unit="IN">
        <x>0</x>
        <y>0</y>
        <z>0</z>
      </location>
      <direction>
        <x>0</x>
        <y>0</y>
        <z>1</z>
      </direction>
    </force>
    <moment name="disturbance-moment-l" frame="BODY">
      <function>
        <description>(J d_w)_x of eq. (1): N m to lbf ft</description>
        <sum>
          <product>
            <property>ptetc/dw-x-radps2</property>
            <value>0.6080462358641776</value>
          </product>
          <product>
            <property>ptetc/dw-z-radps2</property>
            <value>-0.08880248277298275</value>
          </product>
        </sum>
      </function>
      <direction>
        <x>1</x>
        <y>0</y>
        <z>0</z>
      </direction>
    </moment>
    <moment name="disturbance-moment-m" frame="BODY">
      <function>
        <description>(J d_w)_y of eq. (1): N m to lbf ft</description>
        <product>
          <property>ptetc/dw-y-radps2</property>
          <value>0.8371330394296962</value>
        </product>
      </function>
      <direction>
        <x>0</x>
        <y>1</y>
        <z>0</z>
      </direction>
    </moment>
    <moment name="disturbance-moment-n" frame="BODY">
      <function>
        <description>(J d_w)_z of eq. (1): N m to lbf ft</description>
        <sum>
          <product>
            <property>ptetc/dw-x-radps2</property>
            <value>-0.08880248277298275</value>
          </product>
          <product>
            <property>ptetc/dw-z-radps2</property>
            <value>1.2973718205787097</value>
          </product>
        </sum>
      </function>
      <direction>
        <x>0</x>
        <y>0</y>
        <z>1</z>
      </direction>
    </moment>
  </external_reactions>
  <aerodynamics>
    <!-- Surfaces (rad), written by the plant; no FCS. -->
    <property value="0">ptetc/aileron-rad</property>
    <property value="0">ptetc/elevator-rad</property>
    <property value="0">ptetc/rudder-rad</property>
    <!-- Rate derivatives multiply nondimensional rates: p b/2V, q cbar/2V, r b/2V. -->
    <axis name="DRAG">
      <function name="aero/ptetc/drag-polar">
        <description>CD(alpha) qbar S: CD_p + (CL0 + CLalpha alpha)^2 / (pi e AR), e = 0.9 (Beard and McLain eq. 4.11)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <table>
            <independentVar lookup="row">aero/alpha-rad</independentVar>
            <tableData>
              -1.5708 1.7517920672309568
              -1.5 1.5972845819156536
              -1.4 1.3915248278467307
              -1.3 1.2003683025756662
              -1.2 1.0238150061024587
              -1.1 0.8618649384271093
              -1.0 0.714518099549617
              -0.9 0.5817744894699826
              -0.8 0.4636341081882057
              -0.7 0.3600969557042865
              -0.65 0.3138045902615236
              -0.6 0.27116303201822495
              -0.56 0.2396783666072005
              -0.54 0.2248122276295597
              -0.53 0.21759820657270718
              -0.52 0.2105302178038332
              -0.51 0.2036082613229378
              -0.5 0.19683233713002102
              -0.49 0.19020244522508273
              -0.48 0.1837185856081231
              -0.47 0.17738075827914201
              -0.46 0.17118896323813954
              -0.45 0.1651432004851156
              -0.44 0.15924347002007028
              -0.43 0.1534897718430035
              -0.42 0.14788210595391527
              -0.41 0.14242047235280567
              -0.4 0.13710487103967464
              -0.38 0.12691176527734827
              -0.36 0.11730278866693622
              -0.34 0.10827794120843849
              -0.32 0.09983722290185504
              -0.3 0.09198063374718589
              -0.28 0.08470817374443107
              -0.26 0.07801984289359054
              -0.24 0.07191564119466431
              -0.22 0.06639556864765239
              -0.2 0.06145962525255477
              -0.18 0.05710781100937146
              -0.16 0.05334012591810246
              -0.14 0.05015656997874776
              -0.12 0.04755714319130736
              -0.1 0.04554184555578127
              -0.08 0.04411067707216949
              -0.06 0.043263637740472004
              -0.04 0.04300072756068883
              -0.02 0.04332194653281996
              0.0 0.04422729465686539
              0.02 0.045716771932825126
              0.04 0.04779037836069917
              0.06 0.05044811394048752
              0.08 0.05368997867219017
              0.1 0.05751597255580713
              0.12 0.06192609559133839
              0.14 0.06692034777878396
              0.16 0.07249872911814384
              0.18 0.078661239609418
              0.2 0.08540787925260648
              0.22 0.09273864804770927
              0.24 0.10065354599472635
              0.26 0.10915257309365775
              0.28 0.11823572934450345
              0.3 0.12790301474726345
              0.32 0.13815442930193778
              0.34 0.1489899730085264
              0.36 0.1604096458670293
              0.38 0.1724134478774465
              0.4 0.18500137903977804
              0.41 0.19151439305291162
              0.42 0.19817343935402387
              0.43 0.20497851794311467
              0.44 0.211929628820184
              0.45 0.21902677198523196
              0.46 0.2262699474382585
              0.47 0.2336591551792635
              0.48 0.2411943952082472
              0.49 0.2488756675252094
              0.5 0.25670297213015025
              0.51 0.26467630902306966
              0.52 0.2727956782039676
              0.53 0.28106107967284416
              0.54 0.2894725134296993
              0.56 0.3067334778073453
              0.6 0.34300779401838005
              0.65 0.3916364157616916
              0.7 0.4439158447044675
              0.8 0.5594271241884128
              0.9 0.6895416324702155
              1.0 0.8342593695498758
              1.1 0.9935803354273939
              1.2 1.1675045301027691
              1.3 1.3560319535760024
              1.4 1.5591626058470927
              1.5 1.7768964869160417
              1.5708 1.9398816541473634
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/ptetc/drag-CD_de">
        <description>CD_de elevator qbar S</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>ptetc/elevator-rad</property>
          <value>0.0135</value>
        </product>
      </function>
    </axis>
    <axis name="SIDE">
      <function name="aero/ptetc/side-CYbeta">
        <description>CYbeta beta qbar S (SIDE positive right)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/beta-rad</property>
          <value>-0.98</value>
        </product>
      </function>
      <function name="aero/ptetc/side-CY_da">
        <description>CY_da aileron qbar S</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>ptetc/aileron-rad</property>
          <value>0.075</value>
        </product>
      </function>
      <function name="aero/ptetc/side-CY_dr">
        <description>CY_dr rudder qbar S</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>ptetc/rudder-rad</property>
          <value>0.19</value>
        </product>
      </function>
    </axis>
    <axis name="LIFT">
      <function name="aero/ptetc/lift-blended">
        <description>CL(alpha) qbar S: linear lift blended into a flat plate's, M = 50.0, alpha0 = 0.47 rad (Beard and McLain eq. 4.9, 4.10)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <table>
            <independentVar lookup="row">aero/alpha-rad</independentVar>
            <tableData>
              -1.5708 7.346410206594026e-06
              -1.5 -0.1407665005492413
              -1.4 -0.33011398212047044
              -1.3 -0.4967155664123637
              -1.2 -0.629558085405411
              -1.1 -0.7205379456673302
              -1.0 -0.7651474012485928
              -0.9 -0.7628410570093128
              -0.8 -0.717050454135377
              -0.7 -0.6348751655533563
              -0.65 -0.5834819371542812
              -0.6 -0.5301865368914088
              -0.56 -0.5048574265436111
              -0.54 -0.5222113892429643
              -0.53 -0.5501931427482506
              -0.52 -0.5998515277795075
              -0.51 -0.6800285548467604
              -0.5 -0.7995738101780276
              -0.49 -0.9631733962241863
              -0.48 -1.1652745650653837
              -0.47 -1.3862159941601244
              -0.46 -1.596502470380286
              -0.45 -1.7690476855959887
              -0.44 -1.8899468371688573
              -0.43 -1.9598223409307343
              -0.42 -1.9879436131989903
              -0.41 -1.9857455698219397
              -0.4 -1.9631535864060299
              -0.38 -1.8837125816132871
              -0.36 -1.783261510347954
              -0.34 -1.6751967063308235
              -0.32 -1.5644386346096761
              -0.3 -1.452738365089703
              -0.28 -1.3407106333278882
              -0.26 -1.2285696870100677
              -0.24 -1.1163898028079031
              -0.22 -1.004196604109674
              -0.2 -0.8919988831709338
              -0.18 -0.7797996385178186
              -0.16 -0.6675998854325939
              -0.14 -0.5553999647227654
              -0.12 -0.4431999895857156
              -0.1 -0.33099999712548783
              -0.08 -0.2187999992994904
              -0.06 -0.10659999987539974
              -0.04 0.005599999995880696
              -0.02 0.11779999997721853
              0.0 0.22999999997136894
              0.02 0.3421999999344214
              0.04 0.45439999978868795
              0.06 0.5665999992989039
              0.08 0.6787999977357629
              0.1 0.7909999928760681
              0.12 0.9031999780350488
              0.14 1.0153999333249661
              0.16 1.1275998000845975
              0.18 1.2397994065180076
              0.2 1.3519982525306171
              0.22 1.4641948898556028
              0.24 1.576385143012052
              0.26 1.688557020592155
              0.28 1.8006762040632334
              0.3 1.9126447886797975
              0.32 2.0241843564366913
              0.34 2.1345061624927246
              0.36 2.2413892469986423
              0.38 2.3386585880032147
              0.4 2.409669960260406
              0.41 2.423929668160259
              0.42 2.4130488503892185
              0.43 2.3649889968005597
              0.44 2.266031096217933
              0.45 2.105334631765791
              0.46 1.8828337627331388
              0.47 1.6162159941601244
              0.48 1.3389432727125306
              0.49 1.086886450054384
              0.5 0.8834895511289514
              0.51 0.7348618989769342
              0.52 0.6347462905892793
              0.53 0.5720090444099313
              0.54 0.5356950153885882
              0.56 0.509911420153684
              0.6 0.5308770807295079
              0.65 0.5835386986592349
              0.7 0.6348798253492075
              0.8 0.7170504855331504
              0.9 0.7628410572208694
              1.0 0.7651474012500182
              1.1 0.7205379456673398
              1.2 0.629558085405411
              1.3 0.4967155664123637
              1.4 0.33011398212047044
              1.5 0.1407665005492413
              1.5708 -7.346410206594026e-06
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/ptetc/lift-CL_q">
        <description>CL_q q' qbar S</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/ci2vel</property>
          <property>velocities/q-aero-rad_sec</property>
          <value>7.95</value>
        </product>
      </function>
      <function name="aero/ptetc/lift-CL_de">
        <description>CL_de elevator qbar S</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>ptetc/elevator-rad</property>
          <value>0.13</value>
        </product>
      </function>
    </axis>
    <axis name="ROLL">
      <function name="aero/ptetc/roll-Cl0">
        <description>Cl0 qbar S b</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <value>0.0</value>
        </product>
      </function>
      <function name="aero/ptetc/roll-Clbeta">
        <description>Clbeta beta qbar S b</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/beta-rad</property>
          <value>-0.13</value>
        </product>
      </function>
      <function name="aero/ptetc/roll-Clp">
        <description>Clp p' qbar S b</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property>
          <value>-0.51</value>
        </product>
      </function>
      <function name="aero/ptetc/roll-Clr">
        <description>Clr r' qbar S b</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property>
          <value>0.25</value>
        </product>
      </function>
      <function name="aero/ptetc/roll-Cl_da">
        <description>Cl_da aileron qbar S b</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>ptetc/aileron-rad</property>
          <value>0.17</value>
        </product>
      </function>
      <function name="aero/ptetc/roll-Cl_dr">
        <description>Cl_dr rudder qbar S b</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>ptetc/rudder-rad</property>
          <value>0.0024</value>
        </product>
      </function>
    </axis>
    <axis name="PITCH">
      <function name="aero/ptetc/pitch-Cm0">
        <description>Cm0 qbar S cbar</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <value>0.0135</value>
        </product>
      </function>
      <function name="aero/ptetc/pitch-Cmalpha">
        <description>Cmalpha alpha qbar S cbar</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>aero/alpha-rad</property>
          <value>-2.74</value>
        </product>
      </function>
      <function name="aero/ptetc/pitch-Cmq">
        <description>Cmq q' qbar S cbar</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>aero/ci2vel</property>
          <property>velocities/q-aero-rad_sec</property>
          <value>-38.21</value>
        </product>
      </function>
      <function name="aero/ptetc/pitch-Cm_de">
        <description>Cm_de elevator qbar S cbar</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>ptetc/elevator-rad</property>
          <value>-0.99</value>
        </product>
      </function>
    </axis>
    <axis name="YAW">
      <function name="aero/ptetc/yaw-Cn0">
        <description>Cn0 qbar S b</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <value>0.0</value>
        </product>
      </function>
      <function name="aero/ptetc/yaw-Cnbeta">
        <description>Cnbeta beta qbar S b</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/beta-rad</property>
          <value>0.073</value>
        </product>
      </function>
      <function name="aero/ptetc/yaw-Cnp">
        <description>Cnp p' qbar S b</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property>
          <value>0.069</value>
        </product>
      </function>
      <function name="aero/ptetc/yaw-Cnr">
        <description>Cnr r' qbar S b</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property>
          <value>-0.095</value>
        </product>
      </function>
      <function name="aero/ptetc/yaw-Cn_da">
        <description>Cn_da aileron qbar S b</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>ptetc/aileron-rad</property>
          <value>-0.011</value>
        </product>
      </function>
      <function name="aero/ptetc/yaw-Cn_dr">
        <description>Cn_dr rudder qbar S b</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>ptetc/rudder-rad</property>
          <value>-0.069</value>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
