<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="feedthrough3" instantiationToken="{6f1c3e2a-5b4d-4e8f-9a0b-0feed7000003}" description="A parameter, an input and an output of every FMI 3.0 type but Clock, arrays sized by a structural parameter (C test FMU)" author="gust-uq" version="0.1.0" generationTool="hand-written" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="feedthrough3" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="false" canSerializeFMUState="false"/>
  <TypeDefinitions>
    <EnumerationType name="Color">
      <Item name="red" value="1" description="first item"/>
      <Item name="green" value="2" description="second item"/>
      <Item name="blue" value="3" description="third item"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: the call failed; the message says why"/>
    <Category name="logAll" description="Debug messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.125"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time [s]"/>
    <Float32 name="p_Float32" valueReference="1" causality="parameter" variability="fixed" start="2"/>
    <Float32 name="u_Float32" valueReference="2" causality="input" variability="continuous" start="0.5"/>
    <Float32 name="y_Float32" valueReference="3" causality="output" variability="continuous" description="p_Float32 u_Float32 + t (single precision)"/>
    <Float64 name="p_Float64" valueReference="4" causality="parameter" variability="fixed" start="2"/>
    <Float64 name="u_Float64" valueReference="5" causality="input" variability="continuous" start="0.5"/>
    <Float64 name="y_Float64" valueReference="6" causality="output" variability="continuous" description="p_Float64 u_Float64 + t"/>
    <Int8 name="p_Int8" valueReference="7" causality="parameter" variability="fixed" start="3"/>
    <Int8 name="u_Int8" valueReference="8" causality="input" variability="discrete" start="-5"/>
    <Int8 name="y_Int8" valueReference="9" causality="output" variability="discrete" description="u + p + steps"/>
    <UInt8 name="p_UInt8" valueReference="10" causality="parameter" variability="fixed" start="3"/>
    <UInt8 name="u_UInt8" valueReference="11" causality="input" variability="discrete" start="5"/>
    <UInt8 name="y_UInt8" valueReference="12" causality="output" variability="discrete" description="u + p + steps"/>
    <Int16 name="p_Int16" valueReference="13" causality="parameter" variability="fixed" start="-300"/>
    <Int16 name="u_Int16" valueReference="14" causality="input" variability="discrete" start="7"/>
    <Int16 name="y_Int16" valueReference="15" causality="output" variability="discrete" description="u + p + steps"/>
    <UInt16 name="p_UInt16" valueReference="16" causality="parameter" variability="fixed" start="300"/>
    <UInt16 name="u_UInt16" valueReference="17" causality="input" variability="discrete" start="7"/>
    <UInt16 name="y_UInt16" valueReference="18" causality="output" variability="discrete" description="u + p + steps"/>
    <Int32 name="p_Int32" valueReference="19" causality="parameter" variability="fixed" start="-70000"/>
    <Int32 name="u_Int32" valueReference="20" causality="input" variability="discrete" start="11"/>
    <Int32 name="y_Int32" valueReference="21" causality="output" variability="discrete" description="u + p + steps"/>
    <UInt32 name="p_UInt32" valueReference="22" causality="parameter" variability="fixed" start="70000"/>
    <UInt32 name="u_UInt32" valueReference="23" causality="input" variability="discrete" start="11"/>
    <UInt32 name="y_UInt32" valueReference="24" causality="output" variability="discrete" description="u + p + steps"/>
    <Int64 name="p_Int64" valueReference="25" causality="parameter" variability="fixed" start="-5000000000"/>
    <Int64 name="u_Int64" valueReference="26" causality="input" variability="discrete" start="13"/>
    <Int64 name="y_Int64" valueReference="27" causality="output" variability="discrete" description="u + p + steps"/>
    <UInt64 name="p_UInt64" valueReference="28" causality="parameter" variability="fixed" start="5000000000"/>
    <UInt64 name="u_UInt64" valueReference="29" causality="input" variability="discrete" start="13"/>
    <UInt64 name="y_UInt64" valueReference="30" causality="output" variability="discrete" description="u + p + steps"/>
    <Boolean name="p_Boolean" valueReference="31" causality="parameter" variability="fixed" start="false"/>
    <Boolean name="u_Boolean" valueReference="32" causality="input" variability="discrete" start="true"/>
    <Boolean name="y_Boolean" valueReference="33" causality="output" variability="discrete" description="u xor p xor (steps odd)"/>
    <String name="p_String" valueReference="34" causality="parameter" variability="fixed">
      <Start value="p"/>
    </String>
    <String name="u_String" valueReference="35" causality="input" variability="discrete">
      <Start value="u"/>
    </String>
    <String name="y_String" valueReference="36" causality="output" variability="discrete" description="p/u/steps"/>
    <Binary name="p_Binary" valueReference="37" causality="parameter" variability="fixed">
      <Start value="cafe"/>
    </Binary>
    <Binary name="u_Binary" valueReference="38" causality="input" variability="discrete">
      <Start value="010203"/>
    </Binary>
    <Binary name="y_Binary" valueReference="39" causality="output" variability="discrete" description="reversed u, then p, then steps mod 256"/>
    <Enumeration name="p_Enumeration" valueReference="40" declaredType="Color" causality="parameter" variability="fixed" start="1"/>
    <Enumeration name="u_Enumeration" valueReference="41" declaredType="Color" causality="input" variability="discrete" start="2"/>
    <Enumeration name="y_Enumeration" valueReference="42" declaredType="Color" causality="output" variability="discrete" description="1 + ((u - 1) + (p - 1) + steps) mod 3"/>
    <UInt64 name="n" valueReference="50" causality="structuralParameter" variability="fixed" start="3" min="1" max="1000" description="Length of u_vec and y_vec"/>
    <Float64 name="u_vec" valueReference="51" causality="input" variability="continuous" start="1.5 2.5 3.5" description="Array input of n elements (start i + 0.5, i = 1 .. n)">
      <Dimension valueReference="50"/>
    </Float64>
    <Float64 name="y_vec" valueReference="52" causality="output" variability="continuous" description="y_vec[i] = i u_vec[i] + t">
      <Dimension valueReference="50"/>
    </Float64>
    <Float64 name="y_mat" valueReference="53" causality="output" variability="continuous" description="y_mat[i,j] = i t + j">
      <Dimension start="2"/>
      <Dimension start="3"/>
    </Float64>
    <UInt32 name="steps" valueReference="54" causality="output" variability="discrete" description="Completed communication steps"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3"/>
    <Output valueReference="6"/>
    <Output valueReference="9"/>
    <Output valueReference="12"/>
    <Output valueReference="15"/>
    <Output valueReference="18"/>
    <Output valueReference="21"/>
    <Output valueReference="24"/>
    <Output valueReference="27"/>
    <Output valueReference="30"/>
    <Output valueReference="33"/>
    <Output valueReference="36"/>
    <Output valueReference="39"/>
    <Output valueReference="42"/>
    <Output valueReference="52"/>
    <Output valueReference="53"/>
    <Output valueReference="54"/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="27"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="33"/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="39"/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="52"/>
    <InitialUnknown valueReference="53"/>
    <InitialUnknown valueReference="54"/>
  </ModelStructure>
</fmiModelDescription>
