<?xml version="1.0" encoding="UTF-8" ?>
<!--
  SquareDroplet2D: a square patch of one fluid relaxing to a circle of equal area
  (validation.md §6, the PySPH square_droplet set after Morris 2000 / Adami et al. 2010).
  Square 0.3 x 0.3 at the centre of a closed 1 x 1 box (PySPH's box is periodic; sphyrna has
  no periodic boundaries, and the walls are 0.35 from the square), both fluids rho = 1,
  sigma = 1, c0 = 20, nu = 0.2 as the set gives (read as kinematic), dp = 0.0125 (80 x 80
  across the box; R/dp = 13.5), no gravity. PySPH's h = 1.3 dp is for its quintic spline,
  whose support is 3h = 3.9 dp; the Wendland kernel's support is 2h, so h = 1.95 dp gives the
  same support radius (about 48 neighbours). With h = 1.3 dp (support 2.6 dp, 21 neighbours)
  the curvature is too poorly resolved and the jump comes out 17 % low; 1.5 dp gives -10 %,
  1.95 dp -2.6 % (BENCHMARKS.md). Walls: four layers of DBC particles, the innermost on the
  box's sides; the fluid starts dp inside.
  Expected: R_inf = a / sqrt(pi) = 0.1693 and p_in - p_out = sigma / R_inf = 5.908.
  Run: sphyrna run cases/SquareDroplet2D_Def.xml out/SquareDroplet2D
  then: sphyrna droplet cases/SquareDroplet2D_Def.xml out/SquareDroplet2D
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
            <hdp value="1.95" comment="h = 1.95 dp: the support radius of PySPH quintic spline with h = 1.3 dp" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.0125" units_comment="metres (m)">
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
                    <setmkfluid mk="1" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0.35" y="0" z="0.35" />
                        <size x="0.3" y="0" z="0.3" />
                    </drawbox>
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
                <visco value="0.2" comment="kinematic viscosity nu [m^2/s] (laminar)" />
                <phasetype value="0" />
                <surfcoef value="1" />
            </property>
            <property name="outer">
                <rhop0 value="1" />
                <gamma value="7" />
                <cs0 value="20" />
                <visco value="0.2" comment="kinematic viscosity nu [m^2/s] (laminar)" />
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
            <parameter key="Visco" value="0.2" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="0" comment="None: Molteni diffusion (within each phase) erodes the equilibrium density step of the interface band and the jump drifts down (BENCHMARKS.md)" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="MPInterfaceEps" value="0.01" />
            <parameter key="TimeMax" value="0.5" />
            <parameter key="TimeOut" value="0.01" />
            <parameter key="RhopOutMin" value="0" />
            <parameter key="RhopOutMax" value="1e6" />
        </parameters>
    </execution>
</case>
