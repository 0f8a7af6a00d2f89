<?xml version="1.0" encoding="UTF-8"?>
<!--
  A no-op FMU: the baseline for the FMI overhead benchmarks (bench/, benches/fmi_host.rs). It is
  built through the same FMI layer as the spine (crates/fmu-shell, crates/fmu-build) and has the
  spine's input and head output with the same names, value references, types and capabilities,
  so that a host does the same work per step for both; only the model's step is empty.
  instantiationToken is the hash of this file with the token's own value left empty; after editing,
  the build fails and prints the new token to paste here.
-->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="NoopFmu"
  instantiationToken="{6520f003-06cd-dfbe-b5f3-1e003b9085a9}"
  description="No-op co-simulation FMU: headAcceleration is the input held over the last step; a step does nothing else but advance time"
  author="ViscoelasticSpine developers"
  version="0.1.0"
  copyright="Copyright (c) 2026 ViscoelasticSpine developers"
  license="MIT"
  generationTool="ViscoelasticSpine fmu-build"
  variableNamingConvention="structured">

  <CoSimulation
    modelIdentifier="NoopFmu"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    maxOutputDerivativeOrder="1"
    providesIntermediateUpdate="false"
    canReturnEarlyAfterIntermediateUpdate="false"
    hasEventMode="false"/>

  <UnitDefinitions>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <Float64Type name="Time" quantity="Time" unit="s"/>
    <Float64Type name="Acceleration" quantity="Acceleration" unit="m/s2"/>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="Refused values and discarded steps"/>
    <Category name="logStatusError" description="Errors: illegal calls, bad arguments"/>
    <Category name="logCalls" description="Trace of the FMI calls"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="0.3" stepSize="0.001"/>

  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"
      declaredType="Time" description="Simulation time"/>
    <Float64 name="baseAcceleration" valueReference="1" causality="input" variability="continuous"
      declaredType="Acceleration" start="0" description="Input, as the spine's"/>
    <Float64 name="headAcceleration" valueReference="11" causality="output" variability="continuous"
      declaredType="Acceleration" description="The input held over the last step (zero before the first step)"/>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="11" dependencies=""/>
    <InitialUnknown valueReference="11"/>
  </ModelStructure>

  <Annotations>
    <!-- As the spine: fmi2SetRealInputDerivatives (order 1) is accepted, so that fmpy makes the
         same calls per step to both FMUs. -->
    <Annotation type="fmu-build">fmi2.canInterpolateInputs=true</Annotation>
  </Annotations>
</fmiModelDescription>
