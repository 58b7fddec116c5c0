<?xml version="1.0" encoding="UTF-8" ?>
<!--
  OscillatingDroplet2D: mode-2 oscillation of a 2-D drop against Lamb's frequency
  (validation.md §7: omega^2 = (n^3 - n) sigma / ((rho_in + rho_out) R^3)).
  Drop of radius R = 0.2 (area kept) in a closed 1 x 1 box, both fluids rho = 1, sigma = 1,
  no gravity: Lamb's period for n = 2 is T = 0.3245 s. validation.md starts the drop round
  with a divergence-free velocity field; sphyrna has no initial velocity fields, so the drop
  starts at rest as an ellipse with semi-axes R (1 + e) and R / (1 + e), e = 0.1 (same area,
  the same mode). Choices, with reasons: nu = 0.01 (validation.md's set uses 0.05, whose
  damping rate 2 n (n-1) nu / R^2 = 5 1/s would lengthen the period by 3.5 %; with 0.01 the
  shift is 0.1 %), c0 = 20 (ten times the capillary velocity sqrt(sigma/(rho R)) = 2.2),
  Wendland with h = 1.5 dp, dp = 0.005 gives R/dp = 40 (option dp 0.02 for R/dp = 10).
  Background pressure 20 Pa (MPBackgroundPressure; Colagrossi and Landrini 2003), about four
  times sigma/R: without it the particles of the deforming interface lock and the period comes
  out 35-76 % long at R/dp 20-40; with it 12 %, 6.6 % and 5.3 % long at R/dp 10, 20, 40
  (BENCHMARKS.md). The static droplet does not need it.
  Metric: the period of ax - az (drop semi-axes from second moments) from its zero crossings.
  Run: sphyrna run cases/OscillatingDroplet2D_Def.xml out/OscillatingDroplet2D
  then: sphyrna droplet cases/OscillatingDroplet2D_Def.xml out/OscillatingDroplet2D (option series)
-->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="0" units_comment="m/s^2" />
            <rhop0 value="1" comment="Reference density (the phases have their own below)" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="20" comment="Used only for the Part file header; phases have their own cs0" />
            <hdp value="1.5" comment="h = 1.5 dp" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.005" units_comment="metres (m)">
                <pointref x="0" y="0" z="0" />
                <pointmin x="-0.1" y="0" z="-0.1" />
                <pointmax x="1.1" y="0" z="1.1" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="#0.0-3*Dp" y="0" z="#0.0-3*Dp" />
                        <size x="#1.0+6*Dp" y="0" z="#1.0+6*Dp" />
                    </drawbox>
                    <setmkvoid />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="#0.0+Dp" y="0" z="#0.0+Dp" />
                        <size x="#1.0-2*Dp" y="0" z="#1.0-2*Dp" />
                    </drawbox>
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="#0.0+Dp" y="0" z="#0.0+Dp" />
                        <size x="#1.0-2*Dp" y="0" z="#1.0-2*Dp" />
                    </drawbox>
                    <!-- The drop as the nodes inside its shape (drawn full, a shape also takes the nodes within 0.65 dp outside it) -->
                    <setdrawmode mode="solid" />
                    <setmkfluid mk="1" />
                    <drawellipsoid>
                        <point x="0.5" y="0" z="0.5" />
                        <radius x="0.2200000000" y="0" z="0.1818181818" />
                    </drawellipsoid>
                </mainlist>
            </commands>
        </geometry>
        <properties>
            <links>
                <link mkfluid="0" property="outer" />
                <link mkfluid="1" property="drop" />
                <link mkbound="0" property="drop" />
            </links>
            <property name="drop">
                <rhop0 value="1" />
                <gamma value="7" />
                <cs0 value="20" />
                <visco value="0.01" comment="kinematic viscosity nu [m^2/s] (laminar)" />
                <phasetype value="0" />
                <surfcoef value="1" />
            </property>
            <property name="outer">
                <rhop0 value="1" />
                <gamma value="7" />
                <cs0 value="20" />
                <visco value="0.01" comment="kinematic viscosity nu [m^2/s] (laminar)" />
                <phasetype value="0" />
                <surfcoef value="1" />
            </property>
        </properties>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="2" comment="Symplectic" />
            <parameter key="Kernel" value="2" />
            <parameter key="ViscoTreatment" value="3" comment="Laminar" />
            <parameter key="Visco" value="0.01" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="1" comment="Molteni, within each phase" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="MPInterfaceEps" value="0.01" />
            <parameter key="MPBackgroundPressure" value="20" comment="Background pressure (Colagrossi and Landrini 2003), about 4 sigma/R: keeps the particle distribution regular as the drop deforms" />
            <parameter key="TimeMax" value="1.0" />
            <parameter key="TimeOut" value="0.005" />
            <parameter key="RhopOutMin" value="0" />
            <parameter key="RhopOutMax" value="1e6" />
        </parameters>
    </execution>
</case>
