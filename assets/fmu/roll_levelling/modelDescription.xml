<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="roll_levelling"
  guid="{5c3b7d52-2f1e-4b8e-9a41-roll00000002}"
  description="Each frame's downhill lean times a gain, as that frame's differential cylinder rate"
  generationTool="assets/fmu/cosim.c" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="roll_levelling" canHandleVariableCommunicationStepSize="true"
    canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="metre_per_second"><BaseUnit m="1" s="-1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Rate"><Real quantity="Velocity" unit="metre_per_second"/></SimpleType>
  </TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="rear_lean" valueReference="0" causality="input" variability="discrete"
      description="the rear frame's roll toward the downhill side">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="front_lean" valueReference="1" causality="input" variability="discrete"
      description="the front frame's roll toward the downhill side">
      <Real start="0" unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="u_rear" valueReference="2" causality="output" variability="discrete"
      initial="exact" description="differential rate of the rear legs' cylinders">
      <Real start="0" declaredType="Rate"/>
    </ScalarVariable>
    <ScalarVariable name="u_front" valueReference="3" causality="output" variability="discrete"
      initial="exact" description="differential rate of the front legs' cylinders">
      <Real start="0" declaredType="Rate"/>
    </ScalarVariable>
    <ScalarVariable name="gain" valueReference="4" causality="parameter" variability="fixed"
      description="m/s of cylinder rate per rad of lean">
      <Real start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="max_rate" valueReference="5" causality="parameter" variability="fixed">
      <Real start="0.05" declaredType="Rate"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3"/>
      <Unknown index="4"/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
