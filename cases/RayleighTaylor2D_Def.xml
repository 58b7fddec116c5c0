<?xml version="1.0" encoding="UTF-8" ?>
<!--
  RayleighTaylor2D: Rayleigh-Taylor instability (validation.md §8; Colagrossi & Landrini 2003,
  Cummins & Rudman 1999, Grenier et al. 2009). Closed 1 x 2 box with no-slip (DBC) walls,
  heavy fluid (rho = 1.8) above light (rho = 1), Atwood number 0.2857, interface
  z = 1 - 0.15 sin(2 pi x), g = 1, no surface tension, Re = 420 with Re = sqrt(g L^3) / nu
  and L = 1, so nu = 2.38e-3 (validation.md's second definition; viscous linear growth rate
  1.2491 against the inviscid 1.3398). Choices: c0 = 15 for both fluids (Mach about 0.07 at
  the spike speed), Wendland with h = 1.5 dp, dp = 0.02 (50 particles across, as PySPH),
  Symplectic, Molteni diffusion within each phase. Walls: four layers of DBC particles whose
  innermost layer lies on x = 0, x = 1, z = 0 and z = 2; the fluid starts dp inside.
  Compare the interface at t = 1, 3, 5 (Part files at TimeOut 0.1; sphyrna vtk) and the early growth of the amplitude
  A(t) = (bubble top - spike tip) / 2 against A0 cosh(n t).
  Run: sphyrna run cases/RayleighTaylor2D_Def.xml out/RayleighTaylor2D
  then: sphyrna rtgrowth cases/RayleighTaylor2D_Def.xml out/RayleighTaylor2D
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
                        <point x="0.000000" y="0" z="1.000000" />
                        <point x="0.012500" y="0" z="0.988231" />
                        <point x="0.025000" y="0" z="0.976535" />
                        <point x="0.037500" y="0" z="0.964983" />
                        <point x="0.050000" y="0" z="0.953647" />
                        <point x="0.062500" y="0" z="0.942597" />
                        <point x="0.075000" y="0" z="0.931901" />
                        <point x="0.087500" y="0" z="0.921625" />
                        <point x="0.100000" y="0" z="0.911832" />
                        <point x="0.112500" y="0" z="0.902583" />
                        <point x="0.125000" y="0" z="0.893934" />
                        <point x="0.137500" y="0" z="0.885939" />
                        <point x="0.150000" y="0" z="0.878647" />
                        <point x="0.162500" y="0" z="0.872104" />
                        <point x="0.175000" y="0" z="0.866349" />
                        <point x="0.187500" y="0" z="0.861418" />
                        <point x="0.200000" y="0" z="0.857342" />
                        <point x="0.212500" y="0" z="0.854145" />
                        <point x="0.225000" y="0" z="0.851847" />
                        <point x="0.237500" y="0" z="0.850462" />
                        <point x="0.250000" y="0" z="0.850000" />
                        <point x="0.262500" y="0" z="0.850462" />
                        <point x="0.275000" y="0" z="0.851847" />
                        <point x="0.287500" y="0" z="0.854145" />
                        <point x="0.300000" y="0" z="0.857342" />
                        <point x="0.312500" y="0" z="0.861418" />
                        <point x="0.325000" y="0" z="0.866349" />
                        <point x="0.337500" y="0" z="0.872104" />
                        <point x="0.350000" y="0" z="0.878647" />
                        <point x="0.362500" y="0" z="0.885939" />
                        <point x="0.375000" y="0" z="0.893934" />
                        <point x="0.387500" y="0" z="0.902583" />
                        <point x="0.400000" y="0" z="0.911832" />
                        <point x="0.412500" y="0" z="0.921625" />
                        <point x="0.425000" y="0" z="0.931901" />
                        <point x="0.437500" y="0" z="0.942597" />
                        <point x="0.450000" y="0" z="0.953647" />
                        <point x="0.462500" y="0" z="0.964983" />
                        <point x="0.475000" y="0" z="0.976535" />
                        <point x="0.487500" y="0" z="0.988231" />
                        <point x="0.500000" y="0" z="1.000000" />
                        <point x="0.512500" y="0" z="1.011769" />
                        <point x="0.525000" y="0" z="1.023465" />
                        <point x="0.537500" y="0" z="1.035017" />
                        <point x="0.550000" y="0" z="1.046353" />
                        <point x="0.562500" y="0" z="1.057403" />
                        <point x="0.575000" y="0" z="1.068099" />
                        <point x="0.587500" y="0" z="1.078375" />
                        <point x="0.600000" y="0" z="1.088168" />
                        <point x="0.612500" y="0" z="1.097417" />
                        <point x="0.625000" y="0" z="1.106066" />
                        <point x="0.637500" y="0" z="1.114061" />
                        <point x="0.650000" y="0" z="1.121353" />
                        <point x="0.662500" y="0" z="1.127896" />
                        <point x="0.675000" y="0" z="1.133651" />
                        <point x="0.687500" y="0" z="1.138582" />
                        <point x="0.700000" y="0" z="1.142658" />
                        <point x="0.712500" y="0" z="1.145855" />
                        <point x="0.725000" y="0" z="1.148153" />
                        <point x="0.737500" y="0" z="1.149538" />
                        <point x="0.750000" y="0" z="1.150000" />
                        <point x="0.762500" y="0" z="1.149538" />
                        <point x="0.775000" y="0" z="1.148153" />
                        <point x="0.787500" y="0" z="1.145855" />
                        <point x="0.800000" y="0" z="1.142658" />
                        <point x="0.812500" y="0" z="1.138582" />
                        <point x="0.825000" y="0" z="1.133651" />
                        <point x="0.837500" y="0" z="1.127896" />
                        <point x="0.850000" y="0" z="1.121353" />
                        <point x="0.862500" y="0" z="1.114061" />
                        <point x="0.875000" y="0" z="1.106066" />
                        <point x="0.887500" y="0" z="1.097417" />
                        <point x="0.900000" y="0" z="1.088168" />
                        <point x="0.912500" y="0" z="1.078375" />
                        <point x="0.925000" y="0" z="1.068099" />
                        <point x="0.937500" y="0" z="1.057403" />
                        <point x="0.950000" y="0" z="1.046353" />
                        <point x="0.962500" y="0" z="1.035017" />
                        <point x="0.975000" y="0" z="1.023465" />
                        <point x="0.987500" y="0" z="1.011769" />
                        <point x="1.000000" y="0" z="1.000000" />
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
            <parameter key="TimeMax" value="5.0" />
            <parameter key="TimeOut" value="0.1" />
            <parameter key="RhopOutMin" value="0" />
            <parameter key="RhopOutMax" value="1e6" />
        </parameters>
    </execution>
</case>
