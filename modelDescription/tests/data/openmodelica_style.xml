<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
  xsi:noNamespaceSchemaLocation="fmi2ModelDescription.xsd"
  fmiVersion="2.0"
  modelName="Modelica.Mechanics.Rotational.Examples.First"
  guid="{6a29b5e7-0c7b-4b7c-9d59-9f3e2a1c0d11}"
  description="First example: simple drive train"
  generationTool="OpenModelica Compiler OMCompiler v1.22.0"
  generationDateAndTime="2026-12-13T00:00:00Z"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <ModelExchange
    modelIdentifier="Modelica_Mechanics_Rotational_Examples_First">
    <SourceFiles>
      <File name="Modelica_Mechanics_Rotational_Examples_First.c" />
    </SourceFiles>
  </ModelExchange>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1" />
      <DisplayUnit name="deg" factor="57.29577951308232" />
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1" />
      <DisplayUnit name="rev/min" factor="9.549296585513721" />
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1" />
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2" />
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2" />
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Modelica.Units.SI.Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg" />
    </SimpleType>
    <SimpleType name="Modelica.Units.SI.AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s" displayUnit="rev/min" />
    </SimpleType>
    <SimpleType name="Modelica.Units.SI.Inertia">
      <Real quantity="MomentOfInertia" unit="kg.m2" min="0.0" />
    </SimpleType>
    <SimpleType name="Modelica.Units.SI.Torque">
      <Real quantity="Torque" unit="N.m" />
    </SimpleType>
    <SimpleType name="Modelica.Blocks.Types.Init">
      <Enumeration>
        <Item name="NoInit" value="1" description="No initialization (start values are used as guess values with fixed=false)" />
        <Item name="SteadyState" value="2" description="Steady state initialization (derivatives of states are zero)" />
        <Item name="InitialState" value="3" description="Initialization with initial states" />
        <Item name="InitialOutput" value="4" description="Initialization with initial outputs (and steady state of the states if possible)" />
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" />
    <Category name="logSingularLinearSystems" />
    <Category name="logNonlinearSystems" />
    <Category name="logDynamicStateSelection" />
    <Category name="logStatusWarning" />
    <Category name="logStatusDiscard" />
    <Category name="logStatusError" />
    <Category name="logStatusFatal" />
    <Category name="logStatusPending" />
    <Category name="logAll" />
    <Category name="logFmi2Call" />
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" tolerance="1e-06" stepSize="0.002"/>
  <ModelVariables>
  <!-- Index of variable = "1" -->
  <ScalarVariable
    name="inertia1.phi"
    valueReference="0"
    description="Absolute rotation angle of component"
    variability="continuous"
    causality="local"
    initial="exact">
    <Real start="0.0" declaredType="Modelica.Units.SI.Angle"/>
  </ScalarVariable>
  <!-- Index of variable = "2" -->
  <ScalarVariable
    name="inertia1.w"
    valueReference="1"
    description="Absolute angular velocity of component (= der(phi))"
    variability="continuous"
    causality="local"
    initial="exact">
    <Real start="0.0" declaredType="Modelica.Units.SI.AngularVelocity"/>
  </ScalarVariable>
  <!-- Index of variable = "3" -->
  <ScalarVariable
    name="der(inertia1.phi)"
    valueReference="2"
    description="der(Absolute rotation angle of component)"
    variability="continuous"
    causality="local"
    initial="calculated">
    <Real derivative="1" declaredType="Modelica.Units.SI.AngularVelocity"/>
  </ScalarVariable>
  <!-- Index of variable = "4" -->
  <ScalarVariable
    name="der(inertia1.w)"
    valueReference="3"
    description="der(Absolute angular velocity of component (= der(phi)))"
    variability="continuous"
    causality="local"
    initial="calculated">
    <Real derivative="2" unit="rad/s2"/>
  </ScalarVariable>
  <!-- Index of variable = "5" -->
  <ScalarVariable
    name="inertia2.w"
    valueReference="1"
    description="Alias of inertia1.w (rigidly connected)"
    variability="continuous"
    causality="local"
    initial="calculated">
    <Real declaredType="Modelica.Units.SI.AngularVelocity"/>
    <Annotations>
      <Tool name="OpenModelica">
        <alias of="inertia1.w"/>
      </Tool>
    </Annotations>
  </ScalarVariable>
  <!-- Index of variable = "6" -->
  <ScalarVariable
    name="w_out"
    valueReference="1"
    description="Speed output (alias of inertia1.w)"
    variability="continuous"
    causality="output"
    initial="calculated">
    <Real declaredType="Modelica.Units.SI.AngularVelocity"/>
  </ScalarVariable>
  <!-- Index of variable = "7" -->
  <ScalarVariable
    name="tau_in"
    valueReference="4"
    description="Driving torque"
    variability="continuous"
    causality="input">
    <Real start="0.0" declaredType="Modelica.Units.SI.Torque"/>
  </ScalarVariable>
  <!-- Index of variable = "8" -->
  <ScalarVariable
    name="J1"
    valueReference="5"
    description="Moment of inertia"
    variability="fixed"
    causality="parameter"
    initial="exact">
    <Real start="10.0" declaredType="Modelica.Units.SI.Inertia"/>
  </ScalarVariable>
  <!-- Index of variable = "9" -->
  <ScalarVariable
    name="inertia1.J"
    valueReference="6"
    description="Moment of inertia (bound to J1)"
    variability="fixed"
    causality="calculatedParameter"
    initial="calculated">
    <Real declaredType="Modelica.Units.SI.Inertia"/>
  </ScalarVariable>
  <!-- Index of variable = "10" -->
  <ScalarVariable
    name="initType"
    valueReference="0"
    description="Type of initialization"
    variability="constant"
    causality="local">
    <Enumeration declaredType="Modelica.Blocks.Types.Init" start="3"/>
  </ScalarVariable>
  <!-- Index of variable = "11" -->
  <ScalarVariable
    name="inertia1.'stateSelect'"
    valueReference="1"
    variability="constant"
    causality="local">
    <Integer start="3"/>
  </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies="2" dependenciesKind="dependent" />
    </Outputs>
    <Derivatives>
      <Unknown index="3" dependencies="2" dependenciesKind="dependent" />
      <Unknown index="4" dependencies="7" dependenciesKind="dependent" />
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3" dependencies="2" dependenciesKind="dependent" />
      <Unknown index="4" dependencies="7 8" dependenciesKind="dependent dependent" />
      <Unknown index="6" dependencies="2" dependenciesKind="dependent" />
      <Unknown index="9" dependencies="8" dependenciesKind="dependent" />
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
