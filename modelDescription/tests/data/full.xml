<?xml version="1.0" encoding="UTF-8"?>
<!-- Every optional element and attribute of an FMI 2.0 model description, written by hand. -->
<fmiModelDescription
  xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
  fmiVersion="2.0"
  modelName="Full &lt;test&gt; model"
  guid="{a3c1e2f0-1111-2222-3333-444455556666}"
  description="Says &quot;hello&quot; &amp; waves&#10;on two lines"
  author="gust-uq"
  version="1.2.3"
  copyright="(c) 2026 gust-uq"
  license="MIT OR Apache-2.0"
  generationTool="hand"
  generationDateAndTime="2026-12-13T00:00:00Z"
  variableNamingConvention="structured"
  numberOfEventIndicators="2">

  <ModelExchange
    modelIdentifier="full"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="1"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true">
    <SourceFiles>
      <File name="model.c"/>
      <File name="solver.c"/>
    </SourceFiles>
  </ModelExchange>

  <CoSimulation
    modelIdentifier="full"
    needsExecutionTool="0"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true"
    maxOutputDerivativeOrder="1"
    canRunAsynchronuously="true"
    canBeInstantiatedOnlyOncePerProcess="true"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true">
    <SourceFiles>
      <File name="cs.c"/>
    </SourceFiles>
  </CoSimulation>

  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="degC">
      <BaseUnit K="1" offset="273.15"/>
      <DisplayUnit name="degF" factor="1.8" offset="32"/>
    </Unit>
    <Unit name="all">
      <BaseUnit kg="1" m="2" s="-3" A="-1" K="4" mol="5" cd="6" rad="-7" factor="2.5" offset="-0.5"/>
    </Unit>
    <Unit name="none"/>
  </UnitDefinitions>

  <TypeDefinitions>
    <SimpleType name="Force" description="A force">
      <Real quantity="Force" unit="N" displayUnit="kN" relativeQuantity="false" min="-1e6" max="1e6" nominal="1000" unbounded="false"/>
    </SimpleType>
    <SimpleType name="TemperatureDifference">
      <Real quantity="ThermodynamicTemperature" unit="degC" relativeQuantity="true" unbounded="true"/>
    </SimpleType>
    <SimpleType name="Count">
      <Integer quantity="Count" min="0" max="100"/>
    </SimpleType>
    <SimpleType name="Switch">
      <Boolean/>
    </SimpleType>
    <SimpleType name="Label">
      <String/>
    </SimpleType>
    <SimpleType name="Mode" description="Solver mode">
      <Enumeration quantity="Mode">
        <Item name="off" value="0" description="Switched off"/>
        <Item name="on" value="1"/>
        <Item name="auto" value="2" description="Automatic"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logEvents" description="Log events"/>
    <Category name="logAll"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1.5" tolerance="1e-6" stepSize="0.01"/>

  <VendorAnnotations>
    <Tool name="SomeTool">
      <Anything deep="true"><Nested>text &amp; more</Nested></Anything>
    </Tool>
  </VendorAnnotations>

  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time">
      <Real quantity="Time" unit="s"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="x" valueReference="1" causality="output" variability="continuous" initial="exact" description="Position">
      <Real declaredType="Force" quantity="Length" unit="m" min="-10" max="10" nominal="2" start="1.5"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="der(x)" valueReference="2" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" derivative="2" reinit="true"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="Fx[1,12]" valueReference="3" causality="input" variability="continuous" canHandleMultipleSetPerTimeInstant="false" description="Load &lt;panel 1,12&gt;">
      <Real declaredType="Force" displayUnit="kN" start="-2.5e-3"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="wing.sweep" valueReference="4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.1"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="dT" valueReference="5" causality="calculatedParameter" variability="fixed" initial="approx">
      <Real declaredType="TemperatureDifference" start="20" relativeQuantity="true" unbounded="true"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="n" valueReference="0" causality="parameter" variability="tunable">
      <Integer declaredType="Count" quantity="Count" min="1" max="50" start="+7"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="flag" valueReference="0" causality="output" variability="discrete" initial="calculated">
      <Boolean declaredType="Switch"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="enabled" valueReference="1" causality="input" variability="discrete">
      <Boolean start="1"/>
      <Annotations>
        <Tool name="SomeTool"><Whatever/></Tool>
      </Annotations>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="label" valueReference="0" causality="parameter" variability="fixed" initial="exact">
      <String declaredType="Label" start="a &lt;b&gt; &amp; &quot;c&quot;"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="mode" valueReference="1" causality="parameter" variability="tunable" initial="exact" description="Mode">
      <Enumeration declaredType="Mode" quantity="Mode" min="0" max="2" start="2"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="'quoted name'" valueReference="6" variability="constant">
      <Real start="3.141592653589793"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="y" valueReference="7" causality="output">
      <Real unit="N"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="" dependenciesKind=""/>
      <Unknown index="8"/>
      <Unknown index="13" dependencies="2 4" dependenciesKind="dependent constant"/>
    </Outputs>
    <Derivatives>
      <Unknown index="3" dependencies="2 4 5 7" dependenciesKind="fixed tunable discrete dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3" dependencies="2"/>
      <Unknown index="6"/>
      <Unknown index="8"/>
      <Unknown index="13"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
