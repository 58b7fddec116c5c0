<?xml version="1.0" encoding="UTF-8" ?>
<!--
  RayleighTaylorLinear2D: the linear check of the Rayleigh-Taylor instability. Same box,
  fluids, walls, viscosity and numerics as RayleighTaylor2D (Atwood 0.2857, g = 1,
  nu = 2.38e-3, heavy fluid on top), but the interface starts as the box's first wall mode
  with a small amplitude, z = 1 - 0.02 cos(pi x) (k a = 0.063), so linear theory holds:
  the mode grows from rest as a0 cosh(sigma t) with sigma = sqrt(A g k + nu^2 k^4) - nu k^2,
  k = pi / L (L the fluid's width between the walls). Between walls, cos(n pi x / L) are the
  interface's linear modes (free slip); the walls here are no-slip DBC (ViscoBoundFactor 1;
  0 gives free slip). dp = 0.02, 3 s.
  Run: sphyrna run cases/RayleighTaylorLinear2D_Def.xml out/RTLinear
  then: sphyrna rtgrowth cases/RayleighTaylorLinear2D_Def.xml out/RTLinear
  (it fits the mode over its linear range, k a <= 0.1: t <= 1.7 at dp 0.02, where the
  lattice's staircase carries the one-dp amplitude as k a(0) = 0.041, t <= 1.3 at dp 0.01 with
  k a(0) = 0.055; fitting further, into the saturation, gives a lower rate).
-->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-1" units_comment="m/s^2 (non-dimensional g = 1)" />
            <rhop0 value="1.8" comment="Reference density (the phases have their own below)" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="15" comment="Used only for the Part file header; phases have their own cs0" />
            <hdp value="1.5" comment="h = 1.5 dp" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.02" units_comment="metres (m)">
                <pointref x="0" y="0" z="0" />
                <pointmin x="-0.1" y="0" z="-0.1" />
                <pointmax x="1.1" y="0" z="2.1" />
            </definition>
            <commands>
                <mainlist>
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="#0.0+Dp" y="0" z="#0.0+Dp" />
                        <size x="#1.0-2*Dp" y="0" z="#2.0-2*Dp" />
                    </drawbox>
                    <setmkfluid mk="1" />
                    <setdrawmode mode="solid" comment="the nodes inside only: in the default mode full the outline is drawn too, which puts the lattice nodes nearest the curve into the heavy fluid on both sides, lowering the interface by about 0.75 dp on average" />
                    <drawpolygon>
                        <point x="0.000000" y="0" z="0.980000" />
                        <point x="0.012500" y="0" z="0.980015" />
                        <point x="0.025000" y="0" z="0.980062" />
                        <point x="0.037500" y="0" z="0.980139" />
                        <point x="0.050000" y="0" z="0.980246" />
                        <point x="0.062500" y="0" z="0.980384" />
                        <point x="0.075000" y="0" z="0.980553" />
                        <point x="0.087500" y="0" z="0.980751" />
                        <point x="0.100000" y="0" z="0.980979" />
                        <point x="0.112500" y="0" z="0.981236" />
                        <point x="0.125000" y="0" z="0.981522" />
                        <point x="0.137500" y="0" z="0.981837" />
                        <point x="0.150000" y="0" z="0.982180" />
                        <point x="0.162500" y="0" z="0.982550" />
                        <point x="0.175000" y="0" z="0.982947" />
                        <point x="0.187500" y="0" z="0.983371" />
                        <point x="0.200000" y="0" z="0.983820" />
                        <point x="0.212500" y="0" z="0.984294" />
                        <point x="0.225000" y="0" z="0.984792" />
                        <point x="0.237500" y="0" z="0.985314" />
                        <point x="0.250000" y="0" z="0.985858" />
                        <point x="0.262500" y="0" z="0.986424" />
                        <point x="0.275000" y="0" z="0.987011" />
                        <point x="0.287500" y="0" z="0.987618" />
                        <point x="0.300000" y="0" z="0.988244" />
                        <point x="0.312500" y="0" z="0.988889" />
                        <point x="0.325000" y="0" z="0.989550" />
                        <point x="0.337500" y="0" z="0.990228" />
                        <point x="0.350000" y="0" z="0.990920" />
                        <point x="0.362500" y="0" z="0.991627" />
                        <point x="0.375000" y="0" z="0.992346" />
                        <point x="0.387500" y="0" z="0.993078" />
                        <point x="0.400000" y="0" z="0.993820" />
                        <point x="0.412500" y="0" z="0.994571" />
                        <point x="0.425000" y="0" z="0.995331" />
                        <point x="0.437500" y="0" z="0.996098" />
                        <point x="0.450000" y="0" z="0.996871" />
                        <point x="0.462500" y="0" z="0.997649" />
                        <point x="0.475000" y="0" z="0.998431" />
                        <point x="0.487500" y="0" z="0.999215" />
                        <point x="0.500000" y="0" z="1.000000" />
                        <point x="0.512500" y="0" z="1.000785" />
                        <point x="0.525000" y="0" z="1.001569" />
                        <point x="0.537500" y="0" z="1.002351" />
                        <point x="0.550000" y="0" z="1.003129" />
                        <point x="0.562500" y="0" z="1.003902" />
                        <point x="0.575000" y="0" z="1.004669" />
                        <point x="0.587500" y="0" z="1.005429" />
                        <point x="0.600000" y="0" z="1.006180" />
                        <point x="0.612500" y="0" z="1.006922" />
                        <point x="0.625000" y="0" z="1.007654" />
                        <point x="0.637500" y="0" z="1.008373" />
                        <point x="0.650000" y="0" z="1.009080" />
                        <point x="0.662500" y="0" z="1.009772" />
                        <point x="0.675000" y="0" z="1.010450" />
                        <point x="0.687500" y="0" z="1.011111" />
                        <point x="0.700000" y="0" z="1.011756" />
                        <point x="0.712500" y="0" z="1.012382" />
                        <point x="0.725000" y="0" z="1.012989" />
                        <point x="0.737500" y="0" z="1.013576" />
                        <point x="0.750000" y="0" z="1.014142" />
                        <point x="0.762500" y="0" z="1.014686" />
                        <point x="0.775000" y="0" z="1.015208" />
                        <point x="0.787500" y="0" z="1.015706" />
                        <point x="0.800000" y="0" z="1.016180" />
                        <point x="0.812500" y="0" z="1.016629" />
                        <point x="0.825000" y="0" z="1.017053" />
                        <point x="0.837500" y="0" z="1.017450" />
                        <point x="0.850000" y="0" z="1.017820" />
                        <point x="0.862500" y="0" z="1.018163" />
                        <point x="0.875000" y="0" z="1.018478" />
                        <point x="0.887500" y="0" z="1.018764" />
                        <point x="0.900000" y="0" z="1.019021" />
                        <point x="0.912500" y="0" z="1.019249" />
                        <point x="0.925000" y="0" z="1.019447" />
                        <point x="0.937500" y="0" z="1.019616" />
                        <point x="0.950000" y="0" z="1.019754" />
                        <point x="0.962500" y="0" z="1.019861" />
                        <point x="0.975000" y="0" z="1.019938" />
                        <point x="0.987500" y="0" z="1.019985" />
                        <point x="1.000000" y="0" z="1.020000" />
                        <point x="1" y="0" z="#2.0-0.5*Dp" />
                        <point x="0" y="0" z="#2.0-0.5*Dp" />
                    </drawpolygon>
                    <setmkbound mk="0" comment="walls last, so they replace any fluid on their nodes" />
                    <drawbox>
                        <boxfill>all</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="1" y="0" z="2" />
                        <layers vdp="0,1,2,3" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <properties>
            <links>
                <link mkfluid="0" property="light" />
                <link mkfluid="1" property="heavy" />
                <link mkbound="0" property="heavy" />
            </links>
            <property name="heavy">
                <rhop0 value="1.8" />
                <gamma value="7" />
                <cs0 value="15" />
                <visco value="0.00238095" comment="kinematic viscosity nu [m^2/s] (laminar)" />
                <phasetype value="0" />
                <surfcoef value="0" />
            </property>
            <property name="light">
                <rhop0 value="1" />
                <gamma value="7" />
                <cs0 value="15" />
                <visco value="0.00238095" comment="kinematic viscosity nu [m^2/s] (laminar)" />
                <phasetype value="0" />
                <surfcoef value="0" />
            </property>
        </properties>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="2" comment="Symplectic" />
            <parameter key="Kernel" value="2" />
            <parameter key="ViscoTreatment" value="3" comment="Laminar" />
            <parameter key="Visco" value="0.00238095" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="1" comment="Molteni, within each phase" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="MPInterfaceEps" value="0.01" />
            <parameter key="TimeMax" value="3.0" />
            <parameter key="TimeOut" value="0.1" />
            <parameter key="RhopOutMin" value="0" />
            <parameter key="RhopOutMax" value="1e6" />
        </parameters>
    </execution>
</case>
