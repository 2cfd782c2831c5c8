<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="roll_levelling_fmi3"
  instantiationToken="{5c3b7d52-2f1e-4b8e-9a41-roll00000003}"
  description="Each frame's downhill lean times a gain, as that frame's differential cylinder rate"
  generationTool="assets/fmu/cosim3.c" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="roll_levelling_fmi3" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Time" quantity="Time" unit="s"/>
    <Float64Type name="Angle" quantity="Angle" unit="rad"/>
    <Float64Type name="Rate" quantity="Velocity" unit="m/s"/>
  </TypeDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="64" causality="independent" variability="continuous"
      declaredType="Time"/>
    <Float64 name="rear_lean" valueReference="0" causality="input" variability="discrete"
      declaredType="Angle" start="0"/>
    <Float64 name="front_lean" valueReference="1" causality="input" variability="discrete"
      declaredType="Angle" start="0"/>
    <Float64 name="u_rear" valueReference="2" causality="output" variability="discrete"
      declaredType="Rate" initial="exact" start="0"/>
    <Float64 name="u_front" valueReference="3" causality="output" variability="discrete"
      declaredType="Rate" initial="exact" start="0"/>
    <Float64 name="gain" valueReference="4" causality="parameter" variability="fixed" start="0.5"/>
    <Float64 name="max_rate" valueReference="5" causality="parameter" variability="fixed"
      declaredType="Rate" start="0.05"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2"/>
    <Output valueReference="3"/>
  </ModelStructure>
</fmiModelDescription>
