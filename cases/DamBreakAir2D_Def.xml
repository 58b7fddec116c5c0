<?xml version="1.0" encoding="UTF-8" ?>
<!--
  DamBreakAir2D: the dam break of DamBreak2D (Koshizuka & Oka 1996, DualSPHysics 1 m x 2 m
  variant; validation.md §2.3-2.4) with the tank closed by a lid and filled with air, run
  with the two-phase model (numerics.md Part C). Density ratio 1000/1.18 = 847.
  Water as in DamBreak2D (rho0 1000, gamma 7, c0 = 20 sqrt(g 2 m) = 88.6 m/s, so the two
  runs can be compared front to front); air rho0 1.18, gamma 1.4, c0 343 m/s (its physical
  sound speed: B_air = 9.9e4 Pa, about the atmospheric pressure, so the air cushion has the
  physical stiffness; the time step is set by it, 3.9 times shorter than single-phase).
  Surface tension sigma = 0.0728 N/m (air-water). Gas cohesion MPCoefficient 0.1 as the
  LiquidGas dam-break example (Mokos et al. 2015); no background pressure.
  Artificial viscosity 0.02 (alpha, both phases) as DamBreak2D, Wendland, DensityDT 1
  (Molteni 0.1) within each phase. RhopOutMin 0.1 so that air is not excluded.
  Symplectic, not DamBreak2D's Verlet: air caught under the tip of the water tongue is
  compressed and released fast, and the Verlet update rho^{n+1} = rho^{n-1} + 2 dt drho/dt
  overshoots below zero there when 2 dt |drho/dt| > rho (at dp 0.02 it lost 88 air particles
  by density); the Symplectic update rho (2 - eps) / (2 + eps) stays positive for |eps| < 2
  (BENCHMARKS.md, "The air-water dam break with Symplectic").
  Reference data: shared/data/koshizuka_oka_1996_dualsphysics_dimensional.csv (front x(t)).
  Run: sphyrna run cases/DamBreakAir2D_Def.xml out/DamBreakAir2D
-->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" comment="Gravitational acceleration" units_comment="m/s^2" />
            <rhop0 value="1000" comment="Reference density of the fluid" units_comment="kg/m^3" />
            <hswl value="0" auto="true" comment="Maximum still water level to calculate speedofsound using coefsound" units_comment="metres (m)" />
            <gamma value="7" comment="Polytropic constant for water used in the state equation" />
            <speedsystem value="0" auto="true" comment="Maximum system speed (by default the dam-break propagation is used)" />
            <coefsound value="20" comment="Coefficient to multiply speedsystem" />
            <speedsound value="0" auto="true" comment="Speed of sound to use in the simulation (by default speedofsound=coefsound*speedsystem)" />
            <coefh value="1" comment="Coefficient to calculate the smoothing length (h=coefh*sqrt(3*dp^2) in 3D)" />
            <cflnumber value="0.2" comment="Coefficient to multiply dt" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.01" units_comment="metres (m)">
                <pointref x="0" y="0" z="0" />
                <pointmin x="-0.05" y="0" z="-0.05" />
                <pointmax x="4.05" y="0" z="3.05" />
            </definition>
            <commands>
                <mainlist>
                    <setshapemode>actual | dp | bound</setshapemode>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="1" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="4" y="0" z="3" />
                    </drawbox>
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="1" y="0" z="2" />
                    </drawbox>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>all</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="4" y="0" z="3" />
                    </drawbox>
                    <shapeout file="" />
                </mainlist>
            </commands>
        </geometry>
        <properties>
            <links>
                <link mkfluid="0" property="water" />
                <link mkfluid="1" property="air" />
                <link mkbound="0" property="water" />
            </links>
            <property name="water">
                <rhop0 value="1000" />
                <gamma value="7" />
                <cs0 value="88.6" comment="20 sqrt(g 2 m), as DamBreak2D" />
                <visco value="0.02" comment="alpha" />
                <phasetype value="0" />
                <surfcoef value="0.0728" />
            </property>
            <property name="air">
                <rhop0 value="1.18" />
                <gamma value="1.4" />
                <cs0 value="343" />
                <visco value="0.02" />
                <phasetype value="1" />
                <surfcoef value="0.0728" />
            </property>
        </properties>
    </casedef>
    <execution>
        <parameters>
            <parameter key="SavePosDouble" value="0" comment="Saves particle position using double precision (default=0)" />
            <parameter key="StepAlgorithm" value="2" comment="Step Algorithm 1:Verlet, 2:Symplectic (default=1); Symplectic keeps the air density positive (see above)" />
            <parameter key="VerletSteps" value="40" comment="Verlet only: Number of steps to apply Euler timestepping (default=40)" />
            <parameter key="Kernel" value="2" comment="Interaction Kernel 1:Cubic Spline, 2:Wendland (default=2)" />
            <parameter key="ViscoTreatment" value="1" comment="Viscosity formulation 1:Artificial, 2:Laminar+SPS (default=1)" />
            <parameter key="Visco" value="0.02" comment="Viscosity value" />
            <parameter key="ViscoBoundFactor" value="1" comment="Multiply viscosity value with boundary (default=1)" />
            <parameter key="DensityDT" value="1" comment="Density Diffusion Term 0:None, 1:Molteni, 2:Fourtakas, 3:Fourtakas(full) (default=0)" />
            <parameter key="DensityDTvalue" value="0.1" comment="DDT value (default=0.1)" />
            <parameter key="Shifting" value="0" comment="Shifting mode 0:None, 1:Ignore bound, 2:Ignore fixed, 3:Full (default=0)" />
            <parameter key="RigidAlgorithm" value="1" comment="Rigid Algorithm 1:SPH, 2:DEM, 3:Chrono (default=1)" />
            <parameter key="FtPause" value="0.0" comment="Time to freeze the floatings at simulation start (warmup) (default=0)" units_comment="seconds" />
            <parameter key="CoefDtMin" value="0.05" comment="Coefficient to calculate minimum time step dtmin=coefdtmin*h/speedsound (default=0.05)" />
            <parameter key="DtIni" value="0" comment="Initial time step. Use 0 to defult use (default=h/speedsound)" units_comment="seconds" />
            <parameter key="DtMin" value="0" comment="Minimum time step. Use 0 to defult use (default=coefdtmin*h/speedsound)" units_comment="seconds" />
            <parameter key="DtFixed" value="0" comment="Fixed Dt value. Use 0 to disable (default=disabled)" units_comment="seconds" />
            <parameter key="DtAllParticles" value="0" comment="Velocity of particles used to calculate DT. 1:All, 0:Only fluid/floating (default=0)" />
            <parameter key="TimeMax" value="2.0" comment="Time of simulation" units_comment="seconds" />
            <parameter key="TimeOut" value="0.01" comment="Time out data" units_comment="seconds" />
            <parameter key="MPCoefficient" value="0.1" comment="Gas cohesion (Mokos et al. 2015)" />
            <parameter key="RhopOutMin" value="0.1" comment="Minimum rhop valid (default=700)" units_comment="kg/m^3" />
            <parameter key="RhopOutMax" value="1300" comment="Maximum rhop valid (default=1300)" units_comment="kg/m^3" />
        </parameters>
    </execution>
</case>
