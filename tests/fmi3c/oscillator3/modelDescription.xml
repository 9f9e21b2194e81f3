<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="oscillator3" instantiationToken="{2d9b7c41-8e3a-4f5c-b6d2-05c111a70003}" description="Harmonic oscillator integrated by RK4 with a fixed internal step, ending at stop_at (C test FMU)" author="gust-uq" version="0.1.0" generationTool="hand-written" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="oscillator3" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.01" canGetAndSetFMUState="true" canSerializeFMUState="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="J/kg">
      <BaseUnit m="2" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: the call failed; the message says why"/>
    <Category name="logAll" description="Debug messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="5.0" stepSize="0.125"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s" description="Simulation time"/>
    <Float64 name="omega" valueReference="1" causality="parameter" variability="fixed" unit="rad/s" start="2" min="0" description="Angular frequency"/>
    <Float64 name="x0" valueReference="2" causality="parameter" variability="fixed" unit="m" start="1" description="Initial position"/>
    <Float64 name="v0" valueReference="3" causality="parameter" variability="fixed" unit="m/s" start="0" description="Initial velocity"/>
    <Float64 name="stop_at" valueReference="4" causality="parameter" variability="fixed" unit="s" start="1e9" description="Time at which the FMU ends the simulation"/>
    <Float64 name="x" valueReference="5" causality="output" variability="continuous" unit="m" description="Position"/>
    <Float64 name="v" valueReference="6" causality="output" variability="continuous" unit="m/s" description="Velocity"/>
    <Float64 name="energy" valueReference="7" causality="output" variability="continuous" unit="J/kg" description="(v^2 + omega^2 x^2) / 2"/>
    <Float32 name="x_f32" valueReference="8" causality="output" variability="continuous" unit="m" description="Position in single precision"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5"/>
    <Output valueReference="6"/>
    <Output valueReference="7"/>
    <Output valueReference="8"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
  </ModelStructure>
</fmiModelDescription>
