<?xml version="1.0" encoding="UTF-8" ?>
<!--
  DeckImpact2D: regular waves from a piston hitting a horizontal deck, single-phase (water
  only) variant of the seed paper's case (Sun et al. 2015, Procedia Eng. 116:428-435;
  validation.md §10). The flume of WaveFlume2D (20 m, depth 0.6 m, H = 0.15 m, T = 1.2 s,
  second-order piston with a 2-period ramp, damping zone of 2 L at the end) with a deck 1 m
  long and 0.02 m thick from x = 10.0 to 11.0 m, its underside 0.015 m above the still
  water (relative clearance dh/H = 0.1), and 11 pressure probes under it
  (GaugesPress_Deck.csv, 1 kHz).

  Choices the paper leaves open (validation.md §10.4), with the reason for each:
  * Everything of the flume as in WaveFlume2D (see there), so that the measured wave at the
    deck's position (WaveFlume2D's x10 gauge) is the incident wave of this case.
  * Kernel: Wendland C2 with h = 1.5 sqrt(2) dp and density diffusion Fourtakas full (0.1), as
    WaveFlume2D, not the paper's cubic spline: on the 10 m flume at dp 0.04 the cubic spline
    leaves the wave 4 m from the paddle 32 % low against 16 % for Wendland (BENCHMARKS.md
    "Wave decay"), so the wave would reach the deck far below H. Laminar viscosity (water
    nu = 1e-6 m^2/s) as the paper.
  * Deck placement: sphyrna's GenCase (like DualSPHysics's) puts every block on one lattice
    of spacing dp; the deck must sit half a spacing off that lattice for its underside to be
    0.015 m above the still-water level, so its block is shifted by <shiftmk> (a sphyrna
    extension; DualSPHysics's GenCase would ignore it and leave the deck 5 mm lower).
    The expressions keep the clearance at any dp (the run option dp included).
  * Transducers: the paper's Fig. 1(b) is not in its text; 11 points evenly from 0.05 to
    0.95 m from the seaward edge (x = 10.05 ... 10.95 m), 1.5 h below the underside (h = 2.121
    dp: 3.2 cm at dp 0.01, 1.7 cm below the still water): DBC keeps the water about h from the
    wall, so a point closer to it has a cut kernel support and reads nothing (MeasureTool's
    practice, formats.md §6.2: the dam-break points sit 1.5 h in front of the wall). The
    probes read the hydrostatic pressure at rest (about 170 Pa at dp 0.01) and the impact
    pressure transmitted through the water right under the deck.
    The paper's "pressure estimating method from Sun (2010)" is not described: pressure is
    the Shepard-normalised kernel interpolation of MeasureTool (0 where the kernel sum is
    below 0.5, i.e. no water under the deck).
  * Duration 20 s (the paper does not say; 16 wave periods).
  Run: sphyrna run cases/DeckImpact2D_Def.xml out/DeckImpact2D
       scripts/plot-pressure out/DeckImpact2D out/DeckImpact2D_Air
-->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <hswl value="0.6" auto="false" comment="Still-water depth" units_comment="m" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="10" comment="c0 = 10 sqrt(g d) = 24.3 m/s, as WaveFlume2D" />
            <speedsound value="0" auto="true" />
            <coefh value="1.5" comment="as WaveFlume2D" />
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
                    <setmkbound mk="1" comment="deck: 1 m long (x = 10 ... 11 m, particle centres Dp/2 inside the ends), 0.02 m thick; underside 0.015 m above the still-water level" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="#10+Dp/2" y="0" z="#floor((0.615+Dp)/Dp+1e-9)*Dp" />
                        <size x="#1-Dp" y="0" z="#max(0.02-Dp,0)" />
                    </drawbox>
                    <shiftmk mk="1" kind="bound" x="0" y="0" z="#0.615+Dp-floor((0.615+Dp)/Dp+1e-9)*Dp" comment="sphyrna extension: the lowest deck layer at 0.615 + Dp, so that the underside (half a spacing below it) is 0.015 m above the still-water level 0.6 + Dp/2" />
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
                <swl name="x4">
                    <point0 x="4" y="0" z="0.3" />
                    <point2 x="4" y="0" z="0.9" />
                    <pointdp coefdp="0.25" />
                </swl>
                <swl name="x8">
                    <point0 x="8" y="0" z="0.3" />
                    <point2 x="8" y="0" z="0.9" />
                    <pointdp coefdp="0.25" />
                </swl>
                <swl name="x9.5" comment="0.5 m seaward of the deck">
                    <point0 x="9.5" y="0" z="0.3" />
                    <point2 x="9.5" y="0" z="0.9" />
                    <pointdp coefdp="0.25" />
                </swl>
                <pressure name="Deck" comment="11 transducers on the deck underside, numbered from the seaward edge, evenly from 0.05 to 0.95 m (Fig. 1(b) of the paper is not in its text); sampled 1.5 h (3.182 dp) below the underside, where DBC leaves the fluid support whole (on the wall itself DBC gives no fluid pressure: MeasureTool practice, formats.md 6.2)">
                    <computedt value="0.001" comment="1 kHz: impact peaks last milliseconds" />
                    <point x="10.05" y="0" z="#0.615+Dp/2-3.182*Dp" />
                    <point x="10.14" y="0" z="#0.615+Dp/2-3.182*Dp" />
                    <point x="10.23" y="0" z="#0.615+Dp/2-3.182*Dp" />
                    <point x="10.32" y="0" z="#0.615+Dp/2-3.182*Dp" />
                    <point x="10.41" y="0" z="#0.615+Dp/2-3.182*Dp" />
                    <point x="10.50" y="0" z="#0.615+Dp/2-3.182*Dp" />
                    <point x="10.59" y="0" z="#0.615+Dp/2-3.182*Dp" />
                    <point x="10.68" y="0" z="#0.615+Dp/2-3.182*Dp" />
                    <point x="10.77" y="0" z="#0.615+Dp/2-3.182*Dp" />
                    <point x="10.86" y="0" z="#0.615+Dp/2-3.182*Dp" />
                    <point x="10.95" y="0" z="#0.615+Dp/2-3.182*Dp" />
                </pressure>
                <force name="Deck" comment="Fluid pressure force on the deck (mkbound 1) per metre of width, the wave load that the transducers resolve locally">
                    <target mkbound="1" />
                    <computedt value="0.001" comment="1 kHz, as the transducers" />
                </force>
            </gauges>
        </special>
        <parameters>
            <parameter key="StepAlgorithm" value="1" comment="Verlet (DualSPHysics default): one interaction per step" />
            <parameter key="VerletSteps" value="40" />
            <parameter key="Kernel" value="2" comment="Wendland, as WaveFlume2D (header)" />
            <parameter key="ViscoTreatment" value="3" comment="Laminar (Lo &amp; Shao 2002), as the seed paper" />
            <parameter key="Visco" value="1e-6" comment="Kinematic viscosity of water [m^2/s]" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="3" comment="Fourtakas full, as WaveFlume2D" />
            <parameter key="DensityDTvalue" value="0.1" comment="DDT value (default=0.1)" />
            <parameter key="CoefDtMin" value="0.05" />
            <parameter key="TimeMax" value="20" comment="Time of simulation" units_comment="seconds" />
            <parameter key="TimeOut" value="0.1" comment="Time out data" units_comment="seconds" />
        </parameters>
    </execution>
</case>
