<?xml version="1.0" encoding="UTF-8" ?>
<!--
  WaveFlume2D: the numerical flume of the seed paper (Sun et al. 2015, Procedia Eng.
  116:428-435; validation.md §9-10) without the deck. 2-D, 20 m long, still water 0.6 m
  deep, piston wave maker at x = 0, regular waves H = 0.15 m, T = 1.2 s (L = 2.1229 m,
  kd = 1.7758, Biesel stroke 0.0956 m), absorbing zone of two wavelengths at the end.

  Choices the paper leaves open (validation.md §10.4), with the reason for each:
  * Piston, second order (Madsen 1971) with a ramp of 2 periods: the paper names only a
    "moving paddle"; second order suppresses the spurious free second harmonic
    (validation.md §9 remarks), the ramp avoids the start-up shock.
  * Absorbing zone = DualSPHysics damping zone from x = 15.75 to 20 m (2 L), quadratic
    profile, redumax 10 (the DualSPHysics default), overlimit 1 m (past the wall: the whole
    zone up to the wall damps).
  * Fluid spacing dp = 0.01 m as the paper. Boundary particles on the same lattice (dp, three
    layers), not the paper's 0.5 cm: sphyrna's GenCase, like DualSPHysics's, fills every
    block on one lattice of spacing dp, and DBC with a finer wall lattice would need wall
    particles of a different mass; three layers of dp give the same wall thickness as six
    layers of dp/2.
  * Laminar viscosity with water's nu = 1e-6 m^2/s, as the seed paper (not DualSPHysics's
    artificial alpha 0.01 of example 09: at dp 0.04 it damps the wave by a further 4 % of H
    over 2 m, BENCHMARKS.md). Wendland kernel, Verlet (VerletSteps 40, DualSPHysics's default: one interaction per
    step, half the cost of Symplectic's two), CFL 0.2 as DualSPHysics's piston example 09.
  * coefh 1.5 (h = 2.12 dp) and density diffusion Fourtakas full (DensityDT 3, 0.1), not
    example 09's coefh 1.2 and DensityDT 2: measured on the 10 m flume (BENCHMARKS.md "Wave
    decay"), the wave 4 m from the paddle is 4.7 % low at dp 0.02 instead of 9.8 %, at 0.65
    of the run time (a longer dt pays for the larger neighbourhood). The cubic spline, coefh
    1.0 or 1.8, Symplectic, DDT 0.05 and nu = 0 were no better. Wall blocks keep three layers
    (2h = 4.2 dp reaches past them; DensityDT 3 sums over fluid neighbours only). coefsound 10,
    i.e. c0 = 10 sqrt(g d) = 24.3 m/s, 48 times the largest orbital velocity (0.5 m/s): half
    the artificial viscosity and twice the time step of coefsound 20.
  * Gauges: SWL (free-surface elevation) at x = 2, 4, 6, 8 and 10 m (10 m = the deck's
    leading edge in DeckImpact2D) every 0.02 s; GaugesSWL_x4.csv is the gauge 4 m from the
    paddle of the issue's test.
  Run: sphyrna run cases/WaveFlume2D_Def.xml out/WaveFlume2D
       scripts/plot-waves out/WaveFlume2D   (elevation against Stokes second order)
-->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <hswl value="0.6" auto="false" comment="Still-water depth" units_comment="m" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="10" comment="c0 = max(10 sqrt(g d), coefsound sqrt(g d)) = 24.3 m/s, 48 times the largest orbital velocity (0.5 m/s)" />
            <speedsound value="0" auto="true" />
            <coefh value="1.5" comment="h = 1.5 sqrt(2) dp: less wave decay than 1.2 (header)" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.01" units_comment="metres (m)">
                <pointref x="0" y="0" z="0" />
                <pointmin x="-0.3" y="0" z="-0.1" />
                <pointmax x="20.2" y="0" z="1.2" />
            </definition>
            <commands>
                <mainlist>
                    <setshapemode>actual | dp | bound</setshapemode>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="20" y="0" z="0.6" />
                    </drawbox>
                    <setmkbound mk="0" comment="flume: bed under the paddle's whole travel, and the end wall" />
                    <drawbox>
                        <boxfill>bottom | right</boxfill>
                        <point x="-0.3" y="0" z="0" />
                        <size x="20.3" y="0" z="1.1" />
                        <layers vdp="0,1,2" />
                    </drawbox>
                    <setmkbound mk="10" comment="piston: three layers, face at x = 0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="#-2*Dp" y="0" z="#Dp" />
                        <size x="#2*Dp" y="0" z="#1.0-Dp" />
                    </drawbox>
                    <shapeout file="" />
                </mainlist>
            </commands>
        </geometry>
        <motion>
            <objreal ref="10">
                <begin mov="1" start="0" />
                <mvnull id="1" />
            </objreal>
        </motion>
    </casedef>
    <execution>
        <special>
            <wavepaddles>
                <piston>
                    <mkbound value="10" comment="Mk-Bound of selected particles" />
                    <waveorder value="2" comment="Order wave generation 1:1st order, 2:2nd order (def=1)" />
                    <start value="0" comment="Start time (def=0)" />
                    <duration value="0" comment="Movement duration, Zero is the end of simulation (def=0)" />
                    <depth value="0.6" comment="Water depth (def=0)" />
                    <pistondir x="1" y="0" z="0" comment="Movement direction (def=(1,0,0))" />
                    <waveheight value="0.15" comment="Wave height (def=0)" />
                    <waveperiod value="1.2" comment="Wave period (def=1)" />
                    <phase value="0" comment="Initial wave phase in function of PI (def=0)" />
                    <ramp value="2" comment="Periods of ramp (def=0)" />
                    <savemotion periods="20" periodsteps="20" xpos="10" zpos="-0.3" comment="Saves motion data. xpos and zpos are optional. zpos=-depth of the measuring point" />
                </piston>
            </wavepaddles>
            <damping>
                <dampingzone>
                    <limitmin x="15.75" y="0" z="0" comment="Location where minimum reduction is applied" />
                    <limitmax x="20" y="0" z="0" comment="Location where maximum reduction is applied" />
                    <overlimit value="1" comment="The scope of maximum reduction over limitmax (def=0)" />
                    <redumax value="10" comment="Maximum reduction in location limitmax (def=10)" />
                </dampingzone>
            </damping>
            <gauges>
                <default>
                    <computedt value="0.02" comment="Time between measurements. 0:all steps (default=TimeOut)" units_comment="s" />
                    <output value="true" comment="Stores results in CSV file (default=false)" />
                    <outputdt value="0" comment="0: every computed value" />
                </default>
                <swl name="x2">
                    <point0 x="2" y="0" z="0.3" />
                    <point2 x="2" y="0" z="0.9" />
                    <pointdp coefdp="0.25" />
                </swl>
                <swl name="x4">
                    <point0 x="4" y="0" z="0.3" />
                    <point2 x="4" y="0" z="0.9" />
                    <pointdp coefdp="0.25" />
                </swl>
                <swl name="x6">
                    <point0 x="6" y="0" z="0.3" />
                    <point2 x="6" y="0" z="0.9" />
                    <pointdp coefdp="0.25" />
                </swl>
                <swl name="x8">
                    <point0 x="8" y="0" z="0.3" />
                    <point2 x="8" y="0" z="0.9" />
                    <pointdp coefdp="0.25" />
                </swl>
                <swl name="x10">
                    <point0 x="10" y="0" z="0.3" />
                    <point2 x="10" y="0" z="0.9" />
                    <pointdp coefdp="0.25" />
                </swl>
                <swl name="x15">
                    <point0 x="15" y="0" z="0.3" />
                    <point2 x="15" y="0" z="0.9" />
                    <pointdp coefdp="0.25" />
                </swl>
            </gauges>
        </special>
        <parameters>
            <parameter key="StepAlgorithm" value="1" comment="Verlet (DualSPHysics default): one interaction per step" />
            <parameter key="VerletSteps" value="40" />
            <parameter key="Kernel" value="2" comment="Interaction Kernel 1:Cubic Spline, 2:Wendland (default=2)" />
            <parameter key="ViscoTreatment" value="3" comment="Laminar (Lo &amp; Shao 2002), as the seed paper" />
            <parameter key="Visco" value="1e-6" comment="Kinematic viscosity of water [m^2/s]" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="3" comment="Density Diffusion Term 0:None, 1:Molteni, 2:Fourtakas, 3:Fourtakas(full) (default=0); 3: less wave decay than 2 (header)" />
            <parameter key="DensityDTvalue" value="0.1" comment="DDT value (default=0.1)" />
            <parameter key="CoefDtMin" value="0.05" />
            <parameter key="TimeMax" value="20" comment="Time of simulation" units_comment="seconds" />
            <parameter key="TimeOut" value="0.1" comment="Time out data" units_comment="seconds" />
        </parameters>
    </execution>
</case>
