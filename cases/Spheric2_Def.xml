<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Spheric2: SPHERIC benchmark test 2, the 3-D dam break with an obstacle of Kleefsman et al.
  (2005, J. Comput. Phys. 206:363-393), as described in sphyrna's CUDA issue:
  tank 3.22 m x 1 m x 1 m (open top); water column 1.228 m long, 1 m wide and 0.55 m deep
  against the x = 3.22 m wall; box obstacle 0.16 m x 0.40 m x 0.16 m at (0.66, 0.30, 0).
  Symplectic, Wendland, h = 2 dp, artificial viscosity 0.05 with ViscoBoundFactor 0.1,
  DensityDT 3 (Fourtakas full, delta 0.1), DBC.
  Walls are three particle layers outside the tank (drawn as a solid block, then emptied),
  because DensityDT 3 with h/dp = 2 wants several boundary layers (numerics.md A7).
  The water column starts at the first lattice node at or after x = 1.992 m.
  Reference data: the SPHERIC test-2 measurements (water heights H1-H4, pressures P1-P8) are
  not shipped in shared/data; this case is the 3-D performance benchmark.
  Run: sphyrna run cases/Spheric2_Def.xml out/Spheric2 (a smaller dp gives more particles)
-->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" />
            <rhop0 value="1000" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <hdp value="2.0" comment="h = 2 dp" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.02" units_comment="metres (m)">
                <pointref x="0" y="0" z="0" />
                <pointmin x="-0.1" y="-0.1" z="-0.1" />
                <pointmax x="3.4" y="1.1" z="1.1" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="#-3*Dp" y="#-3*Dp" z="#-3*Dp" />
                        <size x="#3.22+6*Dp" y="#1+6*Dp" z="#1+3*Dp" />
                    </drawbox>
                    <setmkvoid />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="3.22" y="1" z="1" />
                    </drawbox>
                    <setmkbound mk="1" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0.66" y="0.30" z="0" />
                        <size x="0.16" y="0.40" z="0.16" />
                    </drawbox>
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="1.992" y="0" z="0" />
                        <size x="1.228" y="1" z="0.55" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="2" comment="Step Algorithm 1:Verlet, 2:Symplectic" />
            <parameter key="Kernel" value="2" comment="Interaction Kernel 1:Cubic Spline, 2:Wendland" />
            <parameter key="ViscoTreatment" value="1" comment="Viscosity formulation 1:Artificial" />
            <parameter key="Visco" value="0.05" comment="Viscosity value" />
            <parameter key="ViscoBoundFactor" value="0.1" comment="Multiply viscosity value with boundary" />
            <parameter key="DensityDT" value="3" comment="Density Diffusion Term 3:Fourtakas(full)" />
            <parameter key="DensityDTvalue" value="0.1" comment="DDT value" />
            <parameter key="TimeMax" value="6.0" units_comment="seconds" />
            <parameter key="TimeOut" value="0.02" units_comment="seconds" />
        </parameters>
    </execution>
</case>
