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
              -1.5708 1.747272067230957
              -1.5 1.5927645819156537
              -1.4 1.3870048278467308
              -1.3 1.1958483025756663
              -1.2 1.0192950061024586
              -1.1 0.8573449384271092
              -1.0 0.7099980995496169
              -0.9 0.5772544894699825
              -0.8 0.45911410818820575
              -0.7 0.35557695570428655
              -0.65 0.3092845902615236
              -0.6 0.266643032018225
              -0.56 0.23515836660720052
              -0.54 0.2202922276295597
              -0.53 0.2130782065727072
              -0.52 0.20601021780383316
              -0.51 0.19908826132293783
              -0.5 0.192312337130021
              -0.49 0.18568244522508276
              -0.48 0.17919858560812313
              -0.47 0.172860758279142
              -0.46 0.16666896323813957
              -0.45 0.16062320048511564
              -0.44 0.1547234700200703
              -0.43 0.14896977184300347
              -0.42 0.1433621059539153
              -0.41 0.13790047235280567
              -0.4 0.13258487103967465
              -0.38 0.12239176527734828
              -0.36 0.11278278866693622
              -0.34 0.1037579412084385
              -0.32 0.09531722290185504
              -0.3 0.08746063374718589
              -0.28 0.08018817374443107
              -0.26 0.07349984289359054
              -0.24 0.06739564119466432
              -0.22 0.061875568647652396
              -0.2 0.056939625252554776
              -0.18 0.05258781100937147
              -0.16 0.04882012591810246
              -0.14 0.045636569978747765
              -0.12 0.043037143191307366
              -0.1 0.041021845555781276
              -0.08 0.03959067707216949
              -0.06 0.03874363774047201
              -0.04 0.038480727560688835
              -0.02 0.038801946532819966
              0.0 0.03970729465686539
              0.02 0.04119677193282513
              0.04 0.04327037836069918
              0.06 0.04592811394048752
              0.08 0.049169978672190175
              0.1 0.05299597255580713
              0.12 0.05740609559133839
              0.14 0.06240034777878396
              0.16 0.06797872911814384
              0.18 0.074141239609418
              0.2 0.08088787925260649
              0.22 0.08821864804770928
              0.24 0.09613354599472636
              0.26 0.10463257309365775
              0.28 0.11371572934450346
              0.3 0.12338301474726346
              0.32 0.13363442930193778
              0.34 0.1444699730085264
              0.36 0.1558896458670293
              0.38 0.16789344787744653
              0.4 0.18048137903977807
              0.41 0.18699439305291166
              0.42 0.19365343935402385
              0.43 0.20045851794311464
              0.44 0.20740962882018404
              0.45 0.214506771985232
              0.46 0.2217499474382585
              0.47 0.22913915517926348
              0.48 0.23667439520824718
              0.49 0.24435566752520937
              0.5 0.25218297213015023
              0.51 0.2601563090230697
              0.52 0.26827567820396764
              0.53 0.2765410796728442
              0.54 0.2849525134296993
              0.56 0.3022134778073453
              0.6 0.3384877940183801
              0.65 0.38711641576169165
              0.7 0.4393958447044675
              0.8 0.5549071241884127
              0.9 0.6850216324702154
              1.0 0.8297393695498757
              1.1 0.9890603354273938
              1.2 1.1629845301027693
              1.3 1.3515119535760025
              1.4 1.5546426058470928
              1.5 1.7723764869160419
              1.5708 1.9353616541473635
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
