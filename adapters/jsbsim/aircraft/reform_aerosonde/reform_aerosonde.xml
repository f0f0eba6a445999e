<?xml version="1.0"?>
<!--
  reform_aerosonde: a small fixed-wing UAV for reform's JSBSim engine (the jsbsim engine of reform simulate).

  Aerodynamics and geometry: the Aerosonde UAV parameters tabulated in
    R. W. Beard and T. W. McLain, "Small Unmanned Aircraft: Theory and Practice",
    Princeton University Press, 2012, Appendix E (Table E.2, "Aerosonde"),
  with the book's force and moment model (its chapter 4): lift blended between the linear model
  and a flat plate by the sigmoid sigma(alpha) (M = 50, alpha0 = 0.4712 rad), drag
  C_Dp + C_L(alpha)^2 / (pi e AR), linear side force and moments in the body axes, and the
  book's propeller model F = 0.5 rho S_prop C_prop ((k_motor delta_t)^2 - Va^2) along body x.

  Loading: the paper's aircraft (Chen et al. 2018: 6.4 kg, 15-20 m/s) instead of the book's
  13.5 kg, which stalls at about 15 m/s with these coefficients; the inertias are the book's
  scaled by the mass ratio 6.4 / 13.5 (same mass distribution). Level flight then needs
  alpha = 8.0 deg at 15 m/s, 2.4 deg at 20 m/s (stall near 10.5 m/s), and the turn at
  r_min = 150 m (bank 8.7 deg at 15 m/s, 15.2 deg at 20 m/s) is well inside the 30 deg limit.

  Inner loops (system "reform-autopilot" below), run at the FDM rate: roll hold (aileron),
  altitude hold through a flight-path and pitch hold (elevator), airspeed hold (throttle) and
  a turn coordinator (rudder: no side force), each a feed-forward from the trim equations plus PI feedback.
  Inputs: ap/roll-cmd-rad, ap/airspeed-cmd-mps, ap/altitude-cmd-m.
-->
<fdm_config name="reform_aerosonde" version="2.0" release="BETA"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:noNamespaceSchemaLocation="http://jsbsim.sourceforge.net/JSBSim.xsd">

  <fileheader>
    <author>reform</author>
    <description>Aerosonde (Beard and McLain 2012, Table E.2) at 6.4 kg, with its autopilot</description>
    <reference refID="BM2012" author="R. W. Beard, T. W. McLain"
               title="Small Unmanned Aircraft: Theory and Practice, Appendix E" date="2012"/>
  </fileheader>

  <metrics>
    <wingarea unit="M2"> 0.55 </wingarea>
    <wingspan unit="M"> 2.8956 </wingspan>
    <chord unit="M"> 0.18994 </chord>
    <htailarea unit="M2"> 0.0 </htailarea>
    <htailarm unit="M"> 0.0 </htailarm>
    <vtailarea unit="M2"> 0.0 </vtailarea>
    <vtailarm unit="M"> 0.0 </vtailarm>
    <!-- Forces and moments act at the centre of gravity, as in the book's model. -->
    <location name="AERORP" unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="EYEPOINT" unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
    <location name="VRP" unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </metrics>

  <mass_balance>
    <!-- Book: 0.8244, 1.135, 1.759, 0.1204 kg m^2 at 13.5 kg; times 6.4 / 13.5. -->
    <ixx unit="KG*M2"> 0.39083 </ixx>
    <iyy unit="KG*M2"> 0.53807 </iyy>
    <izz unit="KG*M2"> 0.83390 </izz>
    <ixz unit="KG*M2"> 0.05708 </ixz>
    <emptywt unit="KG"> 6.4 </emptywt>
    <location name="CG" unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </mass_balance>

  <ground_reactions>
    <!-- Structure points only: the aircraft is started in the air and never lands. -->
    <contact type="STRUCTURE" name="NOSE">
      <location unit="M"> <x> -0.5 </x> <y> 0 </y> <z> 0.2 </z> </location>
      <static_friction> 0.8 </static_friction> <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 2000 </spring_coeff> <damping_coeff unit="N/M/SEC"> 200 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="LEFT_WING">
      <location unit="M"> <x> 0.2 </x> <y> -1.4 </y> <z> 0 </z> </location>
      <static_friction> 0.8 </static_friction> <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 2000 </spring_coeff> <damping_coeff unit="N/M/SEC"> 200 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="RIGHT_WING">
      <location unit="M"> <x> 0.2 </x> <y> 1.4 </y> <z> 0 </z> </location>
      <static_friction> 0.8 </static_friction> <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 2000 </spring_coeff> <damping_coeff unit="N/M/SEC"> 200 </damping_coeff>
    </contact>
  </ground_reactions>

  <propulsion/>

  <external_reactions>
    <!-- The book's propeller model; its magnitude (lbf) is set by the autopilot system. -->
    <force name="thrust" frame="BODY">
      <location unit="M"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
      <direction> <x> 1 </x> <y> 0 </y> <z> 0 </z> </direction>
    </force>
  </external_reactions>

  <system name="reform-autopilot">
    <property value="0.0"> ap/roll-cmd-rad </property>
    <property value="18.0"> ap/airspeed-cmd-mps </property>
    <property value="100.0"> ap/altitude-cmd-m </property>

    <channel name="feed-forward">
      <!-- Lift coefficient a level (or level-turning) flight needs: n W / (qbar S), n = 1/cos(phi). -->
      <fcs_function name="ap/cl-required">
        <function>
          <quotient>
            <property>inertia/weight-lbs</property>
            <max>
              <product>
                <property>aero/qbar-psf</property>
                <property>metrics/Sw-sqft</property>
                <cos><property>attitude/phi-rad</property></cos>
              </product>
              <value>0.1</value>
            </max>
          </quotient>
        </function>
        <clipto> <min> 0.0 </min> <max> 1.5 </max> </clipto>
      </fcs_function>
      <!-- Trim alpha with the elevator that zeroes the pitching moment:
           C_L = (C_L0 - C_Ld_e C_m0 / C_md_e) + alpha (C_La - C_Ld_e C_ma / C_md_e). -->
      <fcs_function name="ap/alpha-ff-rad">
        <function>
          <quotient>
            <difference>
              <property>ap/cl-required</property>
              <value>0.2968336</value>
            </difference>
            <value>3.7236</value>
          </quotient>
        </function>
        <clipto> <min> -0.1 </min> <max> 0.35 </max> </clipto>
      </fcs_function>
      <fcs_function name="ap/elevator-ff-rad">
        <function>
          <!-- delta_e = -(C_m0 + C_ma alpha) / C_md_e, C_md_e = -0.5 -->
          <product>
            <value>2.0</value>
            <sum>
              <value>-0.02338</value>
              <product><value>-0.38</value><property>ap/alpha-ff-rad</property></product>
            </sum>
          </product>
        </function>
      </fcs_function>
      <!-- Throttle for thrust = drag: (k delta_t)^2 = Va^2 + D / (0.5 rho S_prop C_prop). -->
      <fcs_function name="ap/throttle-ff">
        <function>
          <quotient>
            <sqrt>
              <sum>
                <pow><property>velocities/vt-fps</property><value>2</value></pow>
                <quotient>
                  <product>
                    <property>aero/qbar-psf</property>
                    <property>metrics/Sw-sqft</property>
                    <sum>
                      <value>0.0437</value>
                      <quotient>
                        <pow><property>ap/cl-required</property><value>2</value></pow>
                        <value>43.1034</value>
                      </quotient>
                    </sum>
                  </product>
                  <product>
                    <value>0.5</value>
                    <property>atmosphere/rho-slugs_ft3</property>
                    <value>2.181842</value>
                  </product>
                </quotient>
              </sum>
            </sqrt>
            <value>262.4672</value>
          </quotient>
        </function>
      </fcs_function>
    </channel>

    <channel name="roll">
      <summer name="ap/roll-error-rad">
        <input>ap/roll-cmd-rad</input>
        <input>-attitude/phi-rad</input>
      </summer>
      <pid name="ap/roll-integral">
        <input>ap/roll-error-rad</input>
        <kp> 0.0 </kp> <ki> 0.3 </ki> <kd> 0.0 </kd>
        <clipto> <min> -0.15 </min> <max> 0.15 </max> </clipto>
      </pid>
      <fcs_function name="ap/aileron-rad">
        <function>
          <sum>
            <product><value>1.0</value><property>ap/roll-error-rad</property></product>
            <property>ap/roll-integral</property>
            <product><value>-0.05</value><property>velocities/p-aero-rad_sec</property></product>
          </sum>
        </function>
        <clipto> <min> -0.5 </min> <max> 0.5 </max> </clipto>
      </fcs_function>
    </channel>

    <channel name="altitude-and-pitch">
      <summer name="ap/altitude-error-m">
        <input>ap/altitude-cmd-m</input>
        <input>-position/h-sl-meters</input>
      </summer>
      <pid name="ap/altitude-integral">
        <input>ap/altitude-error-m</input>
        <kp> 0.0 </kp> <ki> 0.004 </ki> <kd> 0.0 </kd>
        <clipto> <min> -0.1 </min> <max> 0.1 </max> </clipto>
      </pid>
      <!-- Flight-path angle command, then pitch = trim alpha (rotated by the bank) + gamma. -->
      <fcs_function name="ap/gamma-cmd-rad">
        <function>
          <sum>
            <product><value>0.03</value><property>ap/altitude-error-m</property></product>
            <property>ap/altitude-integral</property>
          </sum>
        </function>
        <clipto> <min> -0.15 </min> <max> 0.15 </max> </clipto>
      </fcs_function>
      <fcs_function name="ap/pitch-cmd-rad">
        <function>
          <sum>
            <product>
              <property>ap/alpha-ff-rad</property>
              <cos><property>attitude/phi-rad</property></cos>
            </product>
            <property>ap/gamma-cmd-rad</property>
          </sum>
        </function>
      </fcs_function>
      <fcs_function name="ap/elevator-rad">
        <function>
          <sum>
            <property>ap/elevator-ff-rad</property>
            <product>
              <value>-1.5</value>
              <difference>
                <property>ap/pitch-cmd-rad</property>
                <property>attitude/theta-rad</property>
              </difference>
            </product>
            <product><value>0.43</value><property>velocities/q-aero-rad_sec</property></product>
          </sum>
        </function>
        <clipto> <min> -0.5 </min> <max> 0.5 </max> </clipto>
      </fcs_function>
    </channel>

    <channel name="airspeed">
      <!-- The reference follows the command at most 1 m/s^2 (the paper's acceleration bound). -->
      <actuator name="ap/airspeed-ref-mps">
        <input>ap/airspeed-cmd-mps</input>
        <rate_limit> 1.0 </rate_limit>
      </actuator>
      <fcs_function name="ap/airspeed-error-mps">
        <function>
          <difference>
            <property>ap/airspeed-ref-mps</property>
            <product><value>0.3048</value><property>velocities/vt-fps</property></product>
          </difference>
        </function>
      </fcs_function>
      <pid name="ap/airspeed-integral">
        <input>ap/airspeed-error-mps</input>
        <kp> 0.0 </kp> <ki> 0.004 </ki> <kd> 0.0 </kd>
        <clipto> <min> -0.1 </min> <max> 0.1 </max> </clipto>
      </pid>
      <fcs_function name="ap/throttle">
        <function>
          <sum>
            <property>ap/throttle-ff</property>
            <product><value>0.015</value><property>ap/airspeed-error-mps</property></product>
            <property>ap/airspeed-integral</property>
          </sum>
        </function>
        <clipto> <min> 0.0 </min> <max> 1.0 </max> </clipto>
      </fcs_function>
      <fcs_function name="ap/thrust-lbs">
        <function>
          <product>
            <value>0.5</value>
            <property>atmosphere/rho-slugs_ft3</property>
            <value>2.181842</value>
            <difference>
              <pow>
                <product><value>262.4672</value><property>ap/throttle</property></product>
                <value>2</value>
              </pow>
              <pow><property>velocities/vt-fps</property><value>2</value></pow>
            </difference>
          </product>
        </function>
        <output>external_reactions/thrust/magnitude</output>
      </fcs_function>
    </channel>

    <channel name="turn-coordinator">
      <!-- Coordinated flight in the pilot's sense (ball centred): the rudder nulls the
           aerodynamic side force, so the lift alone turns the aircraft and a steady turn at
           bank phi has radius v^2 / (g tan phi). (Zero sideslip instead would leave the side
           force of the rudder that holds it, about 5 % of the lift in a 20 deg turn.) -->
      <fcs_function name="ap/side-load-factor">
        <function>
          <quotient>
            <property>forces/fby-aero-lbs</property>
            <property>inertia/weight-lbs</property>
          </quotient>
        </function>
      </fcs_function>
      <pid name="ap/side-load-integral">
        <input>ap/side-load-factor</input>
        <kp> 0.0 </kp> <ki> 3.0 </ki> <kd> 0.0 </kd>
        <clipto> <min> -0.4 </min> <max> 0.4 </max> </clipto>
      </pid>
      <fcs_function name="ap/rudder-rad">
        <function>
          <sum>
            <product><value>0.5</value><property>ap/side-load-factor</property></product>
            <property>ap/side-load-integral</property>
          </sum>
        </function>
        <clipto> <min> -0.5 </min> <max> 0.5 </max> </clipto>
      </fcs_function>
    </channel>
  </system>

  <aerodynamics>
    <!-- sigma(alpha) of the book's eq. (4.10): 0 in the linear range, 1 past stall. -->
    <function name="aero/bm-sigma">
      <quotient>
        <sum>
          <value>1</value>
          <exp><product><value>-50</value><difference><property>aero/alpha-rad</property><value>0.4712</value></difference></product></exp>
          <exp><product><value>50</value><sum><property>aero/alpha-rad</property><value>0.4712</value></sum></product></exp>
        </sum>
        <product>
          <sum>
            <value>1</value>
            <exp><product><value>-50</value><difference><property>aero/alpha-rad</property><value>0.4712</value></difference></product></exp>
          </sum>
          <sum>
            <value>1</value>
            <exp><product><value>50</value><sum><property>aero/alpha-rad</property><value>0.4712</value></sum></product></exp>
          </sum>
        </product>
      </quotient>
    </function>
    <function name="aero/bm-cl-alpha">
      <!-- (1 - sigma)(C_L0 + C_La alpha) + sigma 2 sign(alpha) sin^2(alpha) cos(alpha) -->
      <sum>
        <product>
          <difference><value>1</value><property>aero/bm-sigma</property></difference>
          <sum><value>0.28</value><product><value>3.45</value><property>aero/alpha-rad</property></product></sum>
        </product>
        <product>
          <property>aero/bm-sigma</property>
          <value>2</value>
          <sign><property>aero/alpha-rad</property></sign>
          <pow><sin><property>aero/alpha-rad</property></sin><value>2</value></pow>
          <cos><property>aero/alpha-rad</property></cos>
        </product>
      </sum>
    </function>

    <axis name="LIFT">
      <function name="aero/force/lift">
        <description>Lift: C_L(alpha) + C_Ld_e delta_e (C_Lq = 0)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <sum>
            <property>aero/bm-cl-alpha</property>
            <product><value>-0.36</value><property>ap/elevator-rad</property></product>
          </sum>
        </product>
      </function>
    </axis>

    <axis name="DRAG">
      <function name="aero/force/drag">
        <description>Drag: C_Dp + (C_L0 + C_La alpha)^2 / (pi e AR), e = 0.9, AR = b^2 / S</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <sum>
            <value>0.0437</value>
            <quotient>
              <pow><sum><value>0.28</value><product><value>3.45</value><property>aero/alpha-rad</property></product></sum><value>2</value></pow>
              <value>43.1034</value>
            </quotient>
          </sum>
        </product>
      </function>
    </axis>

    <axis name="SIDE">
      <function name="aero/force/side">
        <description>Side force: C_Yb beta + C_Ydr delta_r (C_Y0 = C_Yp = C_Yr = C_Yda = 0)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <sum>
            <product><value>-0.98</value><property>aero/beta-rad</property></product>
            <product><value>-0.17</value><property>ap/rudder-rad</property></product>
          </sum>
        </product>
      </function>
    </axis>

    <axis name="ROLL">
      <function name="aero/moment/roll">
        <description>Roll: C_lb beta + C_lp b p / 2V + C_lr b r / 2V + C_lda delta_a + C_ldr delta_r</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <sum>
            <product><value>-0.12</value><property>aero/beta-rad</property></product>
            <product><value>-0.26</value><property>aero/bi2vel</property><property>velocities/p-aero-rad_sec</property></product>
            <product><value>0.14</value><property>aero/bi2vel</property><property>velocities/r-aero-rad_sec</property></product>
            <product><value>0.08</value><property>ap/aileron-rad</property></product>
            <product><value>0.105</value><property>ap/rudder-rad</property></product>
          </sum>
        </product>
      </function>
    </axis>

    <axis name="PITCH">
      <function name="aero/moment/pitch">
        <description>Pitch: C_m0 + C_ma alpha + C_mq c q / 2V + C_md_e delta_e</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <sum>
            <value>-0.02338</value>
            <product><value>-0.38</value><property>aero/alpha-rad</property></product>
            <product><value>-3.6</value><property>aero/ci2vel</property><property>velocities/q-aero-rad_sec</property></product>
            <product><value>-0.5</value><property>ap/elevator-rad</property></product>
          </sum>
        </product>
      </function>
    </axis>

    <axis name="YAW">
      <function name="aero/moment/yaw">
        <description>Yaw: C_nb beta + C_np b p / 2V + C_nr b r / 2V + C_nda delta_a + C_ndr delta_r</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <sum>
            <product><value>0.25</value><property>aero/beta-rad</property></product>
            <product><value>0.022</value><property>aero/bi2vel</property><property>velocities/p-aero-rad_sec</property></product>
            <product><value>-0.35</value><property>aero/bi2vel</property><property>velocities/r-aero-rad_sec</property></product>
            <product><value>0.06</value><property>ap/aileron-rad</property></product>
            <product><value>-0.032</value><property>ap/rudder-rad</property></product>
          </sum>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
