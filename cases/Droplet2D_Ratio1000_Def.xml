<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Droplet2D_Ratio1000: the static droplet of Droplet2D_Def.xml with a light outer phase,
  density ratio 1000 (issue 4 bar: jump within 10 % at R/dp = 40, option dp 0.00025).
  The outer phase is a gas: rho0 = 1, gamma = 1.4, c0 = 10 m/s (B = 71 Pa, ten times the
  jump), same kinematic viscosity. The CSF force is density-scaled (MPSurfaceForce 1):
  divided by the mean reference density instead of each particle's own, so the force sits
  on the heavy side, and the pair pressure between phases is density-weighted
  (MPInterfacePressure 1, Hu and Adams 2006), so the light side of the interface sees its
  own pressure. The viscosities are averaged harmonically (MPViscoMean 1). Measured with
  the paper's plain form instead: jump -29 % and spurious currents of 0.5 m/s (R/dp 20);
  with the density-scaled force alone: -61 % (R/dp 20), -44 % (R/dp 40). Everything else
  as below.

  Droplet2D: static droplet, Laplace pressure jump (validation.md §6; numerics.md Part C).
  A circular drop of radius R = 0.01 m (phase "drop") at rest in a second fluid (phase
  "outer") inside a closed 0.04 m x 0.04 m box, no gravity, sigma = 0.0728 N/m (air-water).
  At equilibrium p_in - p_out = sigma / R = 7.28 Pa in 2-D (row Laplace_jump_2D of
  analytic_reference_values.csv); R is taken from the drop's particle count (area kept).
  Density ratio 1 here (both rho0 = 1000); the density-ratio-1000 variant sets the outer
  rhop0 to 1 (cases/README.md, tests/multiphase.rs). dp = 0.0005 gives R/dp = 20
  (6,400 fluid particles); option dp 0.00025 gives R/dp = 40.
  Choices the sources leave open, with reasons:
  - c0 = 2 m/s for the liquids: 20 times the capillary velocity sqrt(sigma/(rho R)) = 0.085
    m/s (Mach 0.05), and B = 571 Pa, about 80 times the jump, so the jump is resolved by a
    density change of 0.2 % (well above float resolution). A gas phase gets c0 = 10 m/s so its
    B (71 Pa at rho0 = 1) still exceeds the jump.
  - laminar viscosity nu = 1e-3 m^2/s in both phases (Morris 2000 uses a viscous drop too):
    the drop starts at uniform pressure and breathes acoustically (period about 25 ms at
    c0 = 2 m/s); nu k^2 with k = 2.4/R damps that mode within about 20 ms, and the jump is
    averaged over the second half of the run (0.075-0.15 s, about three periods of what is
    left of it). Viscosity does not change the equilibrium jump.
  - Wendland kernel with h = 1.5 dp; Symplectic; Molteni density diffusion (0.1) within each
    phase only; interface threshold eps = 0.01 (Morris 2000).
  Run: sphyrna run cases/Droplet2D_Ratio1000_Def.xml out/Droplet2D_Ratio1000
  then: sphyrna droplet cases/Droplet2D_Ratio1000_Def.xml out/Droplet2D_Ratio1000
-->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="0" units_comment="m/s^2" />
            <rhop0 value="1000" comment="Reference density (the drop's; phases below)" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="2" comment="Used only for the Part file header; phases have their own cs0" />
            <hdp value="1.5" comment="h = 1.5 dp" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.0005" units_comment="metres (m)">
                <pointref x="0" y="0" z="0" />
                <pointmin x="-0.03" y="0" z="-0.03" />
                <pointmax x="0.03" y="0" z="0.03" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="#-0.02-3*Dp" y="0" z="#-0.02-3*Dp" />
                        <size x="#0.04+6*Dp" y="0" z="#0.04+6*Dp" />
                    </drawbox>
                    <setmkvoid />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="#-0.02+Dp" y="0" z="#-0.02+Dp" />
                        <size x="#0.04-2*Dp" y="0" z="#0.04-2*Dp" />
                    </drawbox>
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="#-0.02+Dp" y="0" z="#-0.02+Dp" />
                        <size x="#0.04-2*Dp" y="0" z="#0.04-2*Dp" />
                    </drawbox>
                    <!-- The drop as the nodes inside its shape (drawn full, a shape also takes the nodes within 0.65 dp outside it) -->
                    <setdrawmode mode="solid" />
                    <setmkfluid mk="1" />
                    <drawsphere radius="0.01">
                        <point x="0" y="0" z="0" />
                    </drawsphere>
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
                <rhop0 value="1000" />
                <gamma value="7" />
                <cs0 value="2" />
                <visco value="1e-3" comment="kinematic viscosity nu [m^2/s] (laminar)" />
                <phasetype value="0" />
                <surfcoef value="0.0728" />
            </property>
            <property name="outer">
                <rhop0 value="1" />
                <gamma value="1.4" />
                <cs0 value="10" />
                <visco value="1e-3" />
                <phasetype value="1" />
                <surfcoef value="0.0728" />
            </property>
        </properties>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="2" comment="Symplectic" />
            <parameter key="Kernel" value="2" comment="Wendland" />
            <parameter key="ViscoTreatment" value="3" comment="Laminar" />
            <parameter key="Visco" value="1e-3" comment="Default for phases without visco" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="1" comment="Molteni, within each phase" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="MPInterfaceEps" value="0.01" comment="|grad C| > eps/h defines a normal (Morris 2000)" />
            <parameter key="MPBackgroundPressure" value="0" />
            <parameter key="MPCoefficient" value="0" comment="No gas cohesion" />
            <parameter key="MPViscoMean" value="1" comment="Harmonic mean of mu: with the arithmetic mean the gas next to the drop feels mu_drop / rho_gas, 1000 times its own viscosity, and the viscous step limit collapses" />
            <parameter key="MPInterfacePressure" value="1" comment="Density-weighted pair pressure between phases (Hu and Adams 2006): with p_i + p_j the gas next to the drop feels the drop's pressure and the jump comes out at about half" />
            <parameter key="MPSurfaceForce" value="1" comment="Density-scaled CSF: with the paper's sigma kappa grad C / rho_i the gas side is accelerated 1000 times more and the drop blows apart" />
            <parameter key="TimeMax" value="0.15" />
            <parameter key="TimeOut" value="0.002" />
            <parameter key="RhopOutMin" value="0" />
            <parameter key="RhopOutMax" value="3000" />
        </parameters>
    </execution>
</case>
