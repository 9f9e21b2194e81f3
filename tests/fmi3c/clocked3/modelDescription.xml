<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="clocked3" instantiationToken="{9a4e2f10-3c7b-4d1e-8f5a-0c10c4ed0003}" description="Sample-and-hold of u at the ticks of a triggered input clock, in event mode (C test FMU)" author="gust-uq" version="0.1.0" generationTool="hand-written" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="clocked3" canHandleVariableCommunicationStepSize="true" hasEventMode="true"/>
  <LogCategories>
    <Category name="logStatusError" description="Errors: the call failed; the message says why"/>
    <Category name="logAll" description="Debug messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.125"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time [s]"/>
    <Clock name="tick" valueReference="1" causality="input" variability="discrete" intervalVariability="triggered" description="Sampling clock"/>
    <Float64 name="u" valueReference="2" causality="input" variability="continuous" start="0" description="Sampled signal"/>
    <Float64 name="held" valueReference="3" causality="output" variability="discrete" clocks="1" initial="exact" start="0" description="u at the last tick"/>
    <Int32 name="ticks" valueReference="4" causality="output" variability="discrete" clocks="1" initial="exact" start="0" description="Ticks so far"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3"/>
    <Output valueReference="4"/>
  </ModelStructure>
</fmiModelDescription>
