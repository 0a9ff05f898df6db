<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="heave_source" guid="{11739de0-1875-da71-89fe-8f00becde158}" description="Regular heave motion with a smooth start (position, velocity, acceleration) and a force signal following it: a source to drive dat_tensioner alone. riser-cosim." author="riser-cosim developers" version="0.1.0" generationTool="riser-cosim fmi2 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="heave_source" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="false" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="kN/m" factor="0.001"/>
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
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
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
    <ScalarVariable name="heave.amplitude" valueReference="0" description="Amplitude A of the heave motion" causality="parameter" variability="fixed">
      <Real unit="m" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="heave.period" valueReference="1" description="Period T of the heave motion" causality="parameter" variability="fixed">
      <Real unit="s" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="heave.phase" valueReference="2" description="Phase of the heave motion at ramp.start" causality="parameter" variability="fixed">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ramp.start" valueReference="3" description="Start of the smooth ramp 0.5*(1 - cos(pi*s)) of the motion" causality="parameter" variability="fixed">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ramp.duration" valueReference="4" description="Duration of the ramp (0: no ramp)" causality="parameter" variability="fixed">
      <Real unit="s" start="8.0"/>
    </ScalarVariable>
    <ScalarVariable name="force.mean" valueReference="5" description="Mean of the force signal (default: the tensioner&apos;s static set point)" causality="parameter" variability="fixed">
      <Real unit="N" start="374000.0"/>
    </ScalarVariable>
    <ScalarVariable name="force.stiffness" valueReference="6" description="Force per metre of heave, force = force.mean + force.stiffness*heave.z" causality="parameter" variability="fixed">
      <Real unit="N/m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="heave.z" valueReference="7" description="Heave position" causality="output">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="heave.velocity" valueReference="8" description="Heave velocity (connect to a velocity input)" causality="output">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="heave.accel" valueReference="9" description="Heave acceleration (connect to tensioner.platform.accel_z)" causality="output">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="force" valueReference="10" description="Force signal (connect to tensioner.rod.force)" causality="output">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="heave.frequency" valueReference="11" description="Frequency 1/T of the heave motion" causality="calculatedParameter" variability="fixed">
      <Real unit="Hz"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies="" dependenciesKind=""/>
      <Unknown index="9" dependencies="" dependenciesKind=""/>
      <Unknown index="10" dependencies="" dependenciesKind=""/>
      <Unknown index="11" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="9" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="10" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
