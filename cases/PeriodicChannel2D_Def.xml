<?xml version="1.0" encoding="UTF-8" ?>
<!--
  PeriodicChannel2D: a layer of water 0.1 m deep on a flat bed (DBC, three layers), periodic
  along x over 0.4 m (XPeriodicIncZ = 0), set moving at 1 m/s along x at t = 0 (<initials>):
  the layer crosses the periodic faces again and again while the bed's friction slows it.
  Small (400 fluid, 120 fixed at dp = 0.01) and quick: the periodic case of gpu-check and of
  the tests, where particles and their copies pass the faces every few hundred steps. The
  geometry follows dp (the period stays 0.4 m, the depth 0.1 m): 1 M fluid at dp = 0.0002 for
  the cost of periodicity (scripts/bench-periodic-speed.sh).
  Run: sphyrna run cases/PeriodicChannel2D_Def.xml out/PeriodicChannel2D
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
                <pointref x="0" y="0" z="#Dp/2" />
                <pointmin x="-0.05" y="0" z="-0.05" />
                <pointmax x="0.45" y="0" z="0.3" />
            </definition>
            <commands>
                <mainlist>
                    <setshapemode>dp | bound</setshapemode>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="#-Dp/4" y="0" z="#Dp/4" />
                        <size x="#0.4-Dp/2" y="0" z="#0.1-Dp/2" />
                    </drawbox>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="#-Dp/4" y="0" z="#-3*Dp+Dp/4" />
                        <size x="#0.4-Dp/2" y="0" z="#3*Dp-Dp/2" />
                    </drawbox>
                    <shapeout file="" />
                </mainlist>
            </commands>
        </geometry>
        <initials>
            <velocity mkfluid="0" x="1" y="0" z="0" units_comment="m/s" />
        </initials>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="1" comment="Step Algorithm 1:Verlet, 2:Symplectic (default=1)" />
            <parameter key="VerletSteps" value="40" comment="Verlet only: Number of steps to apply Euler timestepping (default=40)" />
            <parameter key="Kernel" value="2" comment="Interaction Kernel 1:Cubic Spline, 2:Wendland (default=2)" />
            <parameter key="ViscoTreatment" value="1" comment="Viscosity formulation 1:Artificial, 2:Laminar+SPS (default=1)" />
            <parameter key="Visco" value="0.01" comment="Viscosity value" />
            <parameter key="ViscoBoundFactor" value="1" comment="Multiply viscosity value with boundary (default=1)" />
            <parameter key="DensityDT" value="2" comment="Density Diffusion Term 0:None, 1:Molteni, 2:Fourtakas, 3:Fourtakas(full) (default=0)" />
            <parameter key="DensityDTvalue" value="0.1" comment="DDT value (default=0.1)" />
            <parameter key="TimeMax" value="1" comment="Time of simulation" units_comment="seconds" />
            <parameter key="TimeOut" value="0.05" comment="Time out data" units_comment="seconds" />
            <parameter key="XPeriodicIncZ" value="0" comment="Periodic along x, no offset in z (its presence makes x periodic)" units_comment="metres (m)" />
        </parameters>
    </execution>
</case>
