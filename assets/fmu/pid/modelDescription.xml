<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="pid" guid="{5c3b7d52-2f1e-4b8e-9a41-pid000000002}"
  description="The simulator's anti-rollover PID (controllers/src/pid.rs) on an index"
  generationTool="assets/fmu/cosim.c" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="pid" canHandleVariableCommunicationStepSize="true"
    canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="0" causality="input" variability="discrete"
      description="the measurement: an index, falling toward 0 as the machine tips">
      <Real start="0" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="output" variability="discrete"
      initial="exact" description="differential cylinder rate, positive raising the downhill side">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="target" valueReference="2" causality="parameter" variability="fixed">
      <Real start="0.5" unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="kp" valueReference="3" causality="parameter" variability="fixed">
      <Real start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="ki" valueReference="4" causality="parameter" variability="fixed">
      <Real start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="kd" valueReference="5" causality="parameter" variability="fixed">
      <Real start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="derivative_filter_s" valueReference="6" causality="parameter"
      variability="fixed">
      <Real start="0.02" unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="output_min" valueReference="7" causality="parameter" variability="fixed">
      <Real start="-0.1" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="output_max" valueReference="8" causality="parameter" variability="fixed">
      <Real start="0.1" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="rate_limit_per_s" valueReference="9" causality="parameter"
      variability="fixed">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="integral" valueReference="10" causality="local" variability="discrete"
      initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="derivative" valueReference="11" causality="local" variability="discrete"
      initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="previous_y" valueReference="12" causality="local" variability="discrete"
      initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="has_previous" valueReference="13" causality="local"
      variability="discrete" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="previous_u" valueReference="14" causality="local" variability="discrete"
      initial="exact">
      <Real start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2"/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
