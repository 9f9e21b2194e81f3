<?xml version="1.0" encoding="UTF-8"?>
<!-- Every element and attribute of an FMI 3.0 description the reader keeps, with values
     that differ from the defaults, so that a field read from the wrong attribute shows. -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Full &lt;3.0&gt; model"
  instantiationToken="{5b0e1f6a-3c2d-4e8f-9a1b-7c6d5e4f3a2b}"
  description="Every type, both kinds of dimensions, every ModelStructure list"
  author="gust-uq"
  version="3.1.4"
  copyright="(c) 2026 gust-uq"
  license="MIT OR Apache-2.0"
  generationTool="hand"
  generationDateAndTime="2026-12-13T00:00:00Z"
  variableNamingConvention="structured">

  <ModelExchange modelIdentifier="full_me" needsExecutionTool="false"
    canBeInstantiatedOnlyOncePerProcess="true" canGetAndSetFMUState="true"
    canSerializeFMUState="false" providesDirectionalDerivatives="true"
    providesAdjointDerivatives="false" providesPerElementDependencies="true"
    needsCompletedIntegratorStep="true">
    <Annotations><Annotation type="org.example"><anything deep="yes"/></Annotation></Annotations>
  </ModelExchange>
  <CoSimulation modelIdentifier="full_cs" needsExecutionTool="true"
    canGetAndSetFMUState="true" canSerializeFMUState="true"
    providesAdjointDerivatives="true"
    canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.001"
    maxOutputDerivativeOrder="2" recommendedIntermediateInputSmoothness="1"
    providesIntermediateUpdate="true" mightReturnEarlyFromDoStep="true"
    canReturnEarlyAfterIntermediateUpdate="true" hasEventMode="true"
    providesEvaluateDiscreteStates="true"/>
  <ScheduledExecution modelIdentifier="full_se" providesDirectionalDerivatives="true"/>

  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
      <DisplayUnit name="km" factor="0.001" offset="0.5">
        <Annotations><Annotation type="x"/></Annotations>
      </DisplayUnit>
    </Unit>
    <Unit name="K"><BaseUnit K="1" factor="1" offset="273.15"/></Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <Float64Type name="Position" description="A length" quantity="Length" unit="m"
      displayUnit="mm" min="-100" max="100" nominal="2.5"/>
    <Float32Type name="Temp" unit="K" min="0"/>
    <Int16Type name="Small" quantity="Count" min="-300" max="300"/>
    <UInt64Type name="Size" max="18446744073709551615"/>
    <BooleanType name="Switch" description="On or off"/>
    <StringType name="Text"/>
    <BinaryType name="Bytes" mimeType="application/octet-stream" maxSize="16"/>
    <EnumerationType name="Mode" quantity="Mode">
      <Item name="off" value="-1" description="Switched off"/>
      <Item name="on" value="1"/>
    </EnumerationType>
    <ClockType name="Tick" intervalVariability="constant" intervalDecimal="0.1"/>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logEvents" description="Events"/>
    <Category name="logStatusError"><Annotations><Annotation type="org.example.empty"/></Annotations></Category>
  </LogCategories>

  <DefaultExperiment startTime="0.5" stopTime="10" tolerance="1e-6" stepSize="0.25">
    <Annotations><Annotation type="org.example.empty"/></Annotations>
  </DefaultExperiment>

  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <UInt64 name="n" valueReference="1" description="Number of points"
      causality="structuralParameter" variability="fixed" start="3" min="1"/>
    <Float64 name="x" valueReference="2" causality="output" initial="exact"
      declaredType="Position" quantity="Length" unit="m" displayUnit="km"
      min="-50" max="50" nominal="3" start="1.5 -2.5e1 0">
      <Annotations><Annotation type="t"/></Annotations>
      <Dimension valueReference="1"/>
      <Alias name="x_alias" description="Another name"/>
    </Float64>
    <Float64 name="der(x)" valueReference="3" derivative="2" reinit="true"
      intermediateUpdate="true">
      <Dimension valueReference="1"/>
    </Float64>
    <Float32 name="T" valueReference="4" causality="input" declaredType="Temp"
      canHandleMultipleSetPerTimeInstant="false" start="293.15"/>
    <Int8 name="i8" valueReference="5" causality="parameter" variability="tunable"
      start="-128 127 0 1 2 3">
      <Dimension start="2"/>
      <Dimension start="3"/>
    </Int8>
    <UInt8 name="u8" valueReference="6" causality="parameter" variability="fixed" start="255"/>
    <Int16 name="i16" valueReference="7" causality="parameter" variability="fixed"
      declaredType="Small" start="-300"/>
    <UInt16 name="u16" valueReference="8" causality="parameter" variability="fixed" start="65535"/>
    <Int32 name="i32" valueReference="9" causality="parameter" variability="fixed" start="-2147483648"/>
    <UInt32 name="u32" valueReference="10" causality="parameter" variability="fixed" start="4294967295"/>
    <Int64 name="i64" valueReference="11" causality="parameter" variability="fixed"
      start="-9223372036854775808" max="9223372036854775807"/>
    <UInt64 name="u64" valueReference="12" causality="parameter" variability="fixed"
      declaredType="Size" start="18446744073709551615"/>
    <Boolean name="b" valueReference="13" causality="parameter" variability="fixed"
      declaredType="Switch" start="true false 1 0">
      <Dimension start="4"/>
    </Boolean>
    <String name="s" valueReference="14" causality="parameter" variability="fixed"
      declaredType="Text" description="Two strings">
      <Dimension start="2"/>
      <Start value="a &quot;quoted&quot; one"/>
      <Start value=""/>
    </String>
    <Binary name="bin" valueReference="15" causality="parameter" variability="fixed"
      declaredType="Bytes" mimeType="application/x-test" maxSize="8">
      <Start value="00ff10"/>
    </Binary>
    <Binary name="bin_attr" valueReference="16" causality="parameter" variability="fixed"
      start="CAFE"/>
    <Enumeration name="mode" valueReference="17" causality="output" variability="discrete"
      declaredType="Mode" min="-1" max="1" initial="exact" start="-1"/>
    <Clock name="tick" valueReference="18" causality="input" declaredType="Tick"
      intervalVariability="constant" intervalDecimal="0.1"/>
    <Float64 name="z" valueReference="19" causality="local" variability="discrete"
      initial="exact" start="0" clocks="18" previous="20"/>
    <Float64 name="z_previous" valueReference="20" causality="local" variability="discrete"
      initial="exact" start="0" clocks="18"/>
    <Float64 name="indicator" valueReference="21"/>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="2" dependencies="2 4" dependenciesKind="dependent constant"/>
    <Output valueReference="17"/>
    <ContinuousStateDerivative valueReference="3" dependencies="2"/>
    <ClockedState valueReference="19" dependencies=""/>
    <InitialUnknown valueReference="3" dependencies="2 4" dependenciesKind="dependent dependent">
      <Annotations><Annotation type="org.example.empty"/></Annotations>
    </InitialUnknown>
    <EventIndicator valueReference="21" dependencies="2"/>
  </ModelStructure>

  <Annotations><Annotation type="vendor"/></Annotations>
</fmiModelDescription>
