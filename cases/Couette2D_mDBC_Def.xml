<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Couette2D_mDBC: start-up of plane Couette flow (Morris, Fox & Zhu 1997; validation.md §3)
  between mDBC2's no-slip walls (Boundary = 2, SlipMode = 2; English et al. 2022, DualSPHysics
  5.4), the upper one a moving body: Poiseuille2D_mDBC's channel without its body force, its
  upper wall (mk 11) set moving at v0 = 2.5e-5 m/s along x at t = 0 (<motion>, mvrect). A gap
  L = 1 mm, periodic along x over 1 mm (XPeriodicIncZ = 0), water of nu = 1e-6 m^2/s at rest;
  the steady profile is linear, v0 z / L, reached over L^2 / (pi^2 nu) = 0.1 s time scales.
  The no-slip wall of the moving lid takes its velocity 2 v_w - v_g from the body's motion.
  Laminar viscosity (ViscoTreatment = 3), 20 particles across the gap (dp = 5e-5 m), Parts
  every 0.0225 s as Poiseuille2D_mDBC's (the series' times 0.0225, 0.045, 0.1125, 0.225 s).
  Run: sphyrna run cases/Couette2D_mDBC_Def.xml out/Couette2D_mDBC
  Check: sphyrna poiseuille of the run, the lower wall at z 0, the gap 1e-3 m, the lid 2.5e-5 m/s
-->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="0" comment="No body force: the lid drives the flow" units_comment="m/s^2" />
            <rhop0 value="1000" comment="Reference density of the fluid" units_comment="kg/m^3" />
            <rhopgradient value="1" comment="Initial density gradient 1:Rhop0, 2:Water column, 3:Max. water height (default=2)" />
            <hswl value="0" auto="true" comment="Maximum still water level to calculate speedofsound using coefsound" units_comment="metres (m)" />
            <gamma value="7" comment="Polytropic constant for water used in the state equation" />
            <speedsystem value="0" auto="true" comment="Maximum system speed (by default the dam-break propagation is used)" />
            <coefsound value="1" comment="Coefficient to multiply speedsystem" />
            <speedsound value="0.1" auto="false" comment="Speed of sound to use in the simulation (by default speedofsound=coefsound*speedsystem)" />
            <coefh value="1.0" comment="Coefficient to calculate the smoothing length (h=coefh*sqrt(3*dp^2) in 3D)" />
            <cflnumber value="0.2" comment="Coefficient to multiply dt" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="5e-5" units_comment="metres (m)">
                <pointref x="0" y="0" z="2.5e-5" />
                <pointmin x="-1e-4" y="0" z="-2e-4" />
                <pointmax x="1.1e-3" y="0" z="1.2e-3" />
            </definition>
            <commands>
                <mainlist>
                    <setshapemode>dp | bound</setshapemode>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="1" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="-1.25e-5" y="0" z="1.25e-5" />
                        <size x="0.975e-3" y="0" z="0.975e-3" />
                    </drawbox>
                    <setmkbound mk="10" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="-1.25e-5" y="0" z="-1.375e-4" />
                        <size x="0.975e-3" y="0" z="1.25e-4" />
                    </drawbox>
                    <setmkbound mk="11" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="-1.25e-5" y="0" z="1.0125e-3" />
                        <size x="0.975e-3" y="0" z="1.25e-4" />
                    </drawbox>
                    <shapeout file="" />
                </mainlist>
            </commands>
        </geometry>
        <motion>
            <objreal ref="11">
                <begin mov="1" start="0" />
                <mvrect id="1" duration="100">
                    <vel x="2.5e-5" y="0" z="0" units_comment="m/s" />
                </mvrect>
            </objreal>
        </motion>
    </casedef>
    <execution>
        <special>
            <initialize>
                <boundnormal_plane mkbound="10">
                    <point auto="true" comment="Half a spacing above the wall's top layer" />
                    <normal x="0" y="0" z="1" />
                    <maxdisth v="2" comment="Maximum distance to the plane, in h" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="11">
                    <point auto="true" comment="Half a spacing below the wall's bottom layer" />
                    <normal x="0" y="0" z="-1" />
                    <maxdisth v="2" comment="Maximum distance to the plane, in h" />
                </boundnormal_plane>
            </initialize>
        </special>
        <parameters>
            <parameter key="Boundary" value="2" comment="Boundary method 1:DBC, 2:mDBC (default=1)" />
            <parameter key="SlipMode" value="2" comment="mDBC slip mode 1:DBC vel=0, 2:No-slip, 3:Free slip (default=1)" />
            <parameter key="SavePosDouble" value="0" comment="Saves particle position using double precision (default=0)" />
            <parameter key="StepAlgorithm" value="2" comment="Step Algorithm 1:Verlet, 2:Symplectic (default=1)" />
            <parameter key="Kernel" value="2" comment="Interaction Kernel 1:Cubic Spline, 2:Wendland (default=2)" />
            <parameter key="ViscoTreatment" value="3" comment="Viscosity formulation 1:Artificial, 2:Laminar+SPS, 3:Laminar (default=1)" />
            <parameter key="Visco" value="1e-6" comment="Kinematic viscosity" units_comment="m^2/s" />
            <parameter key="ViscoBoundFactor" value="1" comment="Multiply viscosity value with boundary (default=1)" />
            <parameter key="DensityDT" value="0" comment="Density Diffusion Term 0:None, 1:Molteni, 2:Fourtakas, 3:Fourtakas(full) (default=0)" />
            <parameter key="Shifting" value="0" comment="Shifting mode 0:None, 1:Ignore bound, 2:Ignore fixed, 3:Full (default=0)" />
            <parameter key="CoefDtMin" value="0.05" comment="Coefficient to calculate minimum time step dtmin=coefdtmin*h/speedsound (default=0.05)" />
            <parameter key="DtIni" value="0" comment="Initial time step. Use 0 to defult use (default=h/speedsound)" units_comment="seconds" />
            <parameter key="DtMin" value="0" comment="Minimum time step. Use 0 to defult use (default=coefdtmin*h/speedsound)" units_comment="seconds" />
            <parameter key="TimeMax" value="0.5625" comment="Time of simulation" units_comment="seconds" />
            <parameter key="TimeOut" value="0.0225" comment="Time out data" units_comment="seconds" />
            <parameter key="RhopOutMin" value="700" comment="Minimum rhop valid (default=700)" units_comment="kg/m^3" />
            <parameter key="RhopOutMax" value="1300" comment="Maximum rhop valid (default=1300)" units_comment="kg/m^3" />
            <parameter key="XPeriodicIncZ" value="0" comment="Periodic along x, no offset in z (its presence makes x periodic)" units_comment="metres (m)" />
        </parameters>
    </execution>
</case>
