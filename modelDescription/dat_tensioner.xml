<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="dat_tensioner" guid="{e3eb85e8-b243-2567-0078-c791be3c206e}" description="Hydro-pneumatic Direct Acting Tensioner (DAT) with a mass element: force on the rod in, rod velocity out (or the reverse). riser-cosim, docs/model.md section 2." author="riser-cosim developers" version="0.1.0" generationTool="riser-cosim fmi2 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="dat_tensioner" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="false" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="J/(kg.K)">
      <BaseUnit m="2" s="-2" K="-1"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
      <DisplayUnit name="degC" offset="-273.15"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="kN/m" factor="0.001"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="0.00001"/>
    </Unit>
    <Unit name="W/K">
      <BaseUnit kg="1" m="2" s="-3" K="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="t" factor="0.001"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000.0"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="cm2" factor="10000.0"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="l" factor="1000.0"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents"/>
    <Category name="logStatusWarning"/>
    <Category name="logStatusDiscard"/>
    <Category name="logStatusError"/>
    <Category name="logStatusFatal"/>
    <Category name="logAll"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="88.0" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="cylinder.A_ann" valueReference="0" description="Annulus (gland-side, oil) area; default sized so that cylinder.force_start is the 374 kN static tension" causality="parameter" variability="fixed">
      <Real unit="m2" start="0.1295916392035453"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.d_rod" valueReference="1" description="Piston rod diameter" causality="parameter" variability="fixed">
      <Real unit="m" start="0.15"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.stroke" valueReference="2" description="Stroke S: rod extension y in [0, S], y = 0 fully retracted (cap-end stop)" causality="parameter" variability="fixed">
      <Real unit="m" start="3.0"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.y0" valueReference="3" description="Start stroke y0" causality="parameter" variability="fixed">
      <Real unit="m" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.dead_length" valueReference="4" description="Dead length at each end of the cylinder" causality="parameter" variability="fixed">
      <Real unit="m" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="piston.mass" valueReference="5" description="Piston-and-rod mass m_p" causality="parameter" variability="fixed">
      <Real unit="kg" start="1500.0"/>
    </ScalarVariable>
    <ScalarVariable name="interface.mass" valueReference="6" description="Interface mass M_int (stack mass represented in the tensioner; its inertial force is removed via rod.accel)" causality="parameter" variability="fixed">
      <Real unit="kg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="lpv.V" valueReference="7" description="Low-pressure vessel volume (cap side, air)" causality="parameter" variability="fixed">
      <Real unit="m3" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="lpv.p0" valueReference="8" description="LPV-circuit gas pressure at the start stroke" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="105000.0"/>
    </ScalarVariable>
    <ScalarVariable name="lpv.T0" valueReference="9" description="LPV-circuit gas temperature at the start" causality="parameter" variability="fixed">
      <Real unit="K" displayUnit="degC" start="293.15"/>
    </ScalarVariable>
    <ScalarVariable name="lpv.hA" valueReference="10" description="LPV-circuit wall heat-transfer conductance" causality="parameter" variability="fixed">
      <Real unit="W/K" start="40.0"/>
    </ScalarVariable>
    <ScalarVariable name="hpv.V" valueReference="11" description="High-pressure vessel volume (accumulator gas side)" causality="parameter" variability="fixed">
      <Real unit="m3" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="hpv.p0" valueReference="12" description="HPV-circuit gas pressure at the start stroke" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="3105000.0"/>
    </ScalarVariable>
    <ScalarVariable name="hpv.T0" valueReference="13" description="HPV-circuit gas temperature at the start" causality="parameter" variability="fixed">
      <Real unit="K" displayUnit="degC" start="293.15"/>
    </ScalarVariable>
    <ScalarVariable name="hpv.hA" valueReference="14" description="HPV-circuit wall heat-transfer conductance" causality="parameter" variability="fixed">
      <Real unit="W/K" start="580.0"/>
    </ScalarVariable>
    <ScalarVariable name="accumulator.A" valueReference="15" description="Accumulator piston area" causality="parameter" variability="fixed">
      <Real unit="m2" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="accumulator.V_gas0" valueReference="16" description="Accumulator gas volume at the start stroke" causality="parameter" variability="fixed">
      <Real unit="m3" start="0.21382620468584976"/>
    </ScalarVariable>
    <ScalarVariable name="accumulator.c" valueReference="17" description="Linear damper on the accumulator piston" causality="parameter" variability="fixed">
      <Real unit="N.s/m" start="50000.0"/>
    </ScalarVariable>
    <ScalarVariable name="oil.rho" valueReference="18" description="Oil density" causality="parameter" variability="fixed">
      <Real unit="kg/m3" start="870.0"/>
    </ScalarVariable>
    <ScalarVariable name="oil.beta" valueReference="19" description="Oil bulk modulus (used when oil.compressible)" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="1700000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="line.Cd" valueReference="20" description="Discharge coefficient of the line orifice and the ARV" causality="parameter" variability="fixed">
      <Real unit="1" start="0.61"/>
    </ScalarVariable>
    <ScalarVariable name="line.A" valueReference="21" description="Oil line orifice area" causality="parameter" variability="fixed">
      <Real unit="m2" start="0.03"/>
    </ScalarVariable>
    <ScalarVariable name="line.Q_laminar" valueReference="22" description="Laminar transition flow of the orifice regularisation" causality="parameter" variability="fixed">
      <Real unit="m3/s" start="0.0003"/>
    </ScalarVariable>
    <ScalarVariable name="arv.A" valueReference="23" description="Anti-recoil valve area when closed" causality="parameter" variability="fixed">
      <Real unit="m2" start="0.002900352233857706"/>
    </ScalarVariable>
    <ScalarVariable name="arv.t_close" valueReference="24" description="ARV closing time after the trigger" causality="parameter" variability="fixed">
      <Real unit="s" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="endstop.k" valueReference="25" description="End-stop contact stiffness (both ends)" causality="parameter" variability="fixed">
      <Real unit="N/m" start="1000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="endstop.d" valueReference="26" description="End-stop contact damping (both ends)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" start="1000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="friction.coulomb" valueReference="27" description="Seal Coulomb friction force" causality="parameter" variability="fixed">
      <Real unit="N" start="3000.0"/>
    </ScalarVariable>
    <ScalarVariable name="friction.v_coulomb" valueReference="28" description="Velocity scale of the smoothed Coulomb friction" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="friction.viscous" valueReference="29" description="Seal viscous friction coefficient" causality="parameter" variability="fixed">
      <Real unit="N.s/m" start="10000.0"/>
    </ScalarVariable>
    <ScalarVariable name="env.T_amb" valueReference="30" description="Ambient temperature" causality="parameter" variability="fixed">
      <Real unit="K" displayUnit="degC" start="293.15"/>
    </ScalarVariable>
    <ScalarVariable name="env.p_amb" valueReference="31" description="Ambient pressure on the rod end" causality="parameter" variability="fixed">
      <Real unit="Pa" displayUnit="bar" start="101325.0"/>
    </ScalarVariable>
    <ScalarVariable name="env.g" valueReference="32" description="Gravitational acceleration" causality="parameter" variability="fixed">
      <Real unit="m/s2" start="9.80665"/>
    </ScalarVariable>
    <ScalarVariable name="gas.R" valueReference="33" description="Specific gas constant" causality="parameter" variability="fixed">
      <Real unit="J/(kg.K)" start="287.05"/>
    </ScalarVariable>
    <ScalarVariable name="gas.cv" valueReference="34" description="Specific heat at constant volume" causality="parameter" variability="fixed">
      <Real unit="J/(kg.K)" start="718.0"/>
    </ScalarVariable>
    <ScalarVariable name="solver.h_max" valueReference="35" description="Largest internal integration step" causality="parameter" variability="fixed">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="solver.rel_tol" valueReference="36" description="Relative tolerance of the internal adaptive integrator" causality="parameter" variability="fixed">
      <Real unit="1" start="0.0000000001"/>
    </ScalarVariable>
    <ScalarVariable name="rod.force" valueReference="37" description="Force pulling the rod out (the wire tension); kinetic-kinematic mode" causality="input">
      <Real unit="N" start="373999.99999999994"/>
    </ScalarVariable>
    <ScalarVariable name="rod.accel" valueReference="38" description="Rod-end extension acceleration reported by the riser side (used when interface.mass &gt; 0)" causality="input">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="platform.accel_z" valueReference="39" description="Vertical acceleration of the platform at the cylinder" causality="input">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rod.velocity" valueReference="40" description="Rod extension velocity; kinematic-kinetic mode (coupling.mode = 1)" causality="input">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="piston.stroke" valueReference="41" description="Rod extension y (0 = fully retracted)" causality="output">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="piston.payout" valueReference="42" description="Stroke change since the start, y - y0" causality="output">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="piston.velocity" valueReference="43" description="Rod extension velocity (the winch payout rate)" causality="output">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="piston.accel" valueReference="44" description="Rod extension acceleration" causality="output">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.force" valueReference="45" description="Hydraulic force pulling the rod in, p_o*A_ann - p_L*A_cap + p_amb*A_rod" causality="output">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="lpv.p" valueReference="46" description="LPV-circuit (cap side) gas pressure" causality="output">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="lpv.T" valueReference="47" description="LPV-circuit gas temperature" causality="output">
      <Real unit="K" displayUnit="degC"/>
    </ScalarVariable>
    <ScalarVariable name="hpv.p" valueReference="48" description="HPV-circuit (accumulator) gas pressure" causality="output">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="hpv.T" valueReference="49" description="HPV-circuit gas temperature" causality="output">
      <Real unit="K" displayUnit="degC"/>
    </ScalarVariable>
    <ScalarVariable name="annulus.p" valueReference="50" description="Oil pressure in the annulus" causality="output">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="accumulator.position" valueReference="51" description="Accumulator piston displacement from its start position" causality="output">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="endstop.force" valueReference="52" description="End-stop contact force (positive pushes the rod out, at the cap end)" causality="output">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="arv.area" valueReference="53" description="Current ARV flow area" causality="output">
      <Real unit="m2"/>
    </ScalarVariable>
    <ScalarVariable name="rod.force_out" valueReference="54" description="Rod force the riser side must feel; kinematic-kinetic mode output" causality="output">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="cylinder.force_start" valueReference="55" description="Rod force that holds the piston at rest at y0 with the gas at its start state (the static wire tension)" causality="calculatedParameter" variability="fixed">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="coupling.mode" valueReference="0" description="Exchange direction: 0 = force in, velocity out (kinetic-kinematic, default); 1 = velocity in, force out (kinematic-kinetic)" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="endstop.contacts" valueReference="1" description="Number of end-stop contact episodes so far (both ends)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="oil.compressible" valueReference="0" description="Oil compressibility with bulk modulus oil.beta as an extra pressure state" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="arv.enabled" valueReference="1" description="Anti-recoil valve present (off in the paper&apos;s basic system)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="arv.trigger" valueReference="2" description="ARV trigger: the valve starts closing when this becomes true (connect riser.disconnected)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="42" dependencies="" dependenciesKind=""/>
      <Unknown index="43" dependencies="" dependenciesKind=""/>
      <Unknown index="44" dependencies="41" dependenciesKind="dependent"/>
      <Unknown index="45" dependencies="38 39 40" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="46" dependencies="41" dependenciesKind="dependent"/>
      <Unknown index="47" dependencies="" dependenciesKind=""/>
      <Unknown index="48" dependencies="" dependenciesKind=""/>
      <Unknown index="49" dependencies="" dependenciesKind=""/>
      <Unknown index="50" dependencies="" dependenciesKind=""/>
      <Unknown index="51" dependencies="41" dependenciesKind="dependent"/>
      <Unknown index="52" dependencies="" dependenciesKind=""/>
      <Unknown index="53" dependencies="41" dependenciesKind="dependent"/>
      <Unknown index="54" dependencies="" dependenciesKind=""/>
      <Unknown index="55" dependencies="38 40 41" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="58" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 41 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 41 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 41 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 41 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 40 41 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 57 59 60" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
