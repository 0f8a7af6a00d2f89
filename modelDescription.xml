<?xml version="1.0" encoding="UTF-8"?>
<!--
  The one source of truth for both FMUs. build.rs (through crates/fmu-build) reads this FMI 3.0
  description, checks it, generates the Rust variable table and derives the FMI 2.0 description.
  instantiationToken is the hash of this file with the token's own value left empty; after editing,
  the build fails and prints the new token to paste here (the example "token" of crates/fmu-build
  prints it too).
  Enumeration Material: Elastic = 1, Maxwell = 2, StandardLinearSolid = 3 (FMI 2.0 tools traditionally
  count items from 1).
  Everything is measured from the 1 g rest state, since gravity is not in the rod model:
  baseAcceleration is kinematic (0 at rest), stresses and hipForce are beyond their rest values
  (exact by linearity: the response to gravity alone is added by whoever needs the totals).
-->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="ViscoelasticSpine"
  instantiationToken="{6fb8ca78-ca2c-5745-a9e9-3532e7980452}"
  description="Viscoelastic (Maxwell) rod model of the human spine under +Gz base acceleration (1968): head acceleration, stress along the spine, compression and peaks"
  author="ViscoelasticSpine developers"
  version="0.1.0"
  copyright="Copyright (c) 2026 ViscoelasticSpine developers"
  license="MIT"
  generationTool="ViscoelasticSpine fmu-build"
  variableNamingConvention="structured">

  <CoSimulation
    modelIdentifier="ViscoelasticSpine"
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
      <DisplayUnit name="g" factor="0.10197162129779283"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="ft" factor="3.280839895013123"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="ft/s" factor="3.280839895013123"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="kPa" factor="0.001"/>
      <DisplayUnit name="MPa" factor="1e-06"/>
      <DisplayUnit name="lbf/ft2" factor="0.02088543423315013"/>
    </Unit>
    <Unit name="Pa.s">
      <BaseUnit kg="1" m="-1" s="-1"/>
      <DisplayUnit name="poise" factor="10"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="cm2" factor="10000"/>
      <DisplayUnit name="in2" factor="1550.0031000062002"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="lb" factor="2.2046226218487757"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
      <DisplayUnit name="lbf" factor="0.22480894309971047"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
      <DisplayUnit name="slug/ft3" factor="0.0019403203319797162"/>
    </Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <Float64Type name="Time" quantity="Time" unit="s" displayUnit="ms"/>
    <Float64Type name="Acceleration" quantity="Acceleration" unit="m/s2" displayUnit="g"/>
    <Float64Type name="Length" quantity="Length" unit="m" displayUnit="ft"/>
    <Float64Type name="Velocity" quantity="Velocity" unit="m/s" displayUnit="ft/s"/>
    <Float64Type name="Density" quantity="Density" unit="kg/m3" displayUnit="slug/ft3"/>
    <Float64Type name="Modulus" quantity="Pressure" unit="Pa" displayUnit="MPa"/>
    <Float64Type name="Stress" quantity="Pressure" unit="Pa" displayUnit="kPa"/>
    <Float64Type name="Viscosity" quantity="DynamicViscosity" unit="Pa.s" displayUnit="poise"/>
    <Float64Type name="Area" quantity="Area" unit="m2" displayUnit="cm2"/>
    <Float64Type name="Mass" quantity="Mass" unit="kg"/>
    <Float64Type name="StrainRate" quantity="StrainRate" unit="1/s"/>
    <Float64Type name="Force" quantity="Force" unit="N" displayUnit="kN"/>
    <Float64Type name="Deflection" quantity="Length" unit="m"/>
    <EnumerationType name="Material">
      <Item name="Elastic" value="1" description="Linear elastic rod (no damping)"/>
      <Item name="Maxwell" value="2" description="Maxwell viscoelastic rod (spring and dashpot in series)"/>
      <Item name="StandardLinearSolid" value="3" description="Standard linear solid (spring equilibriumModulus in parallel with a Maxwell arm): settles under a held load"/>
    </EnumerationType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusWarning" description="Warnings, including validity warnings (strain above 10 %)"/>
    <Category name="logStatusDiscard" description="Refused values and discarded steps"/>
    <Category name="logStatusError" description="Errors: illegal calls, bad arguments, invalid parameters"/>
    <Category name="logCalls" description="Trace of the FMI calls"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="0.3" stepSize="0.001"/>

  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"
      declaredType="Time" description="Simulation time"/>
    <Float64 name="baseAcceleration" valueReference="1" causality="input" variability="continuous"
      declaredType="Acceleration" start="0"
      description="Kinematic acceleration of the hip along the spine, positive upward (0 at rest, not an accelerometer's specific force)"/>
    <Float64 name="length" valueReference="2" causality="parameter" variability="fixed"
      declaredType="Length" start="0.762" description="Length of the spine (hip to head), > 0"/>
    <Float64 name="density" valueReference="3" causality="parameter" variability="fixed"
      declaredType="Density" start="1855.4" description="Mass density of the rod, > 0"/>
    <Float64 name="youngsModulus" valueReference="4" causality="parameter" variability="fixed"
      declaredType="Modulus" start="1197000" description="Young's modulus of the rod, > 0"/>
    <Enumeration name="material" valueReference="5" causality="parameter" variability="fixed"
      declaredType="Material" start="2" description="Constitutive law: 1 = Elastic, 2 = Maxwell (the paper's, creeps under a held load), 3 = StandardLinearSolid (settles)"/>
    <Int32 name="cells" valueReference="6" causality="parameter" variability="fixed"
      start="100" min="1" max="100000" description="Number of grid cells along the spine"/>
    <Float64 name="viscosity" valueReference="7" causality="parameter" variability="tunable"
      declaredType="Viscosity" start="100000" description="Dashpot viscosity of the Maxwell rod or of the standard linear solid's Maxwell arm, > 0 (tunable between steps)"/>
    <Float64 name="waveSpeed" valueReference="8" causality="calculatedParameter" variability="fixed"
      declaredType="Velocity" description="Elastic wave speed sqrt(youngsModulus/density)"/>
    <Float64 name="waveTravelTime" valueReference="9" causality="calculatedParameter" variability="fixed"
      declaredType="Time" description="Time a wave takes from hip to head, length/waveSpeed"/>
    <Float64 name="internalStepSize" valueReference="10" causality="calculatedParameter" variability="fixed"
      declaredType="Time" description="Internal grid time step, length/(cells*waveSpeed)"/>
    <Float64 name="headAcceleration" valueReference="11" causality="output" variability="continuous"
      declaredType="Acceleration" description="Acceleration of the head end along the spine, positive upward"/>
    <Float64 name="hipStress" valueReference="13" causality="output" variability="continuous"
      declaredType="Stress" description="Stress at the hip (x = 0), negative in compression"/>
    <Float64 name="spineCompression" valueReference="14" causality="output" variability="continuous"
      declaredType="Length" description="Shortening of the spine u(0) - u(L), positive when the spine shortens"/>
    <Float64 name="peakHeadAcceleration" valueReference="15" causality="output" variability="continuous"
      declaredType="Acceleration" description="Largest (signed, most upward) head acceleration so far"/>
    <Float64 name="peakHeadAccelerationTime" valueReference="16" causality="output" variability="continuous"
      declaredType="Time" description="Time of peakHeadAcceleration"/>
    <Float64 name="peakCompressiveStress" valueReference="17" causality="output" variability="continuous"
      declaredType="Stress" description="Most compressive stress so far anywhere along the spine (signed: negative in compression)"/>
    <Float64 name="peakStressPosition" valueReference="18" causality="output" variability="continuous"
      declaredType="Length" description="Distance from the hip where peakCompressiveStress occurred"/>
    <Float64 name="peakStressTime" valueReference="19" causality="output" variability="continuous"
      declaredType="Time" description="Time of peakCompressiveStress"/>
    <Float64 name="crossSectionArea" valueReference="20" causality="parameter" variability="fixed"
      declaredType="Area" start="0.0212"
      description="Cross-section area A of the rod, > 0: spineMass, hipForce and, when headMass > 0, the head's motion M a(L) = -A sigma(L) depend on it; default: rho A L = 29.97 kg, a typical effective upper-body mass"/>
    <Float64 name="spineMass" valueReference="21" causality="calculatedParameter" variability="fixed"
      declaredType="Mass" description="Mass of the rod, density * crossSectionArea * length (leave it out of the seat's occupant mass)"/>
    <Float64 name="hipForce" valueReference="22" causality="output" variability="continuous"
      declaredType="Force" description="Load of the spine on the pelvis beyond the 1 g rest load, -crossSectionArea * hipStress, positive in compression"/>
    <Float64 name="dynamicResponseIndex" valueReference="23" causality="output" variability="continuous"
      description="Dynamic Response Index so far, omega^2 max(x) / g of x'' + 2 zeta omega x' + omega^2 x = baseAcceleration (omega = 52.9 rad/s, zeta = 0.224); 18 is about 5 % risk of spinal injury"/>
    <Float64 name="driDeflection" valueReference="24" causality="output" variability="continuous"
      declaredType="Deflection" description="Deflection x of the DRI model, positive in compression"/>
    <Float64 name="equilibriumModulus" valueReference="25" causality="parameter" variability="fixed"
      declaredType="Modulus" start="400000"
      description="Equilibrium modulus E_inf of the standard linear solid, 0 &lt; E_inf &lt; youngsModulus (used and checked only for that material; the default is illustrative, not measured)"/>
    <Float64 name="headMass" valueReference="26" causality="parameter" variability="fixed"
      declaredType="Mass" start="0"
      description="Mass of a rigid head at the top of the spine, >= 0 (0: the paper's free end); the head moves by M a(L) = -crossSectionArea sigma(L)"/>
    <Float64 name="carriedMass" valueReference="27" causality="calculatedParameter" variability="fixed"
      declaredType="Mass" description="Mass the pelvis carries, spineMass + headMass (a seat model's rest weight includes it: leave it out of the occupant mass)"/>
    <Float64 name="peakStrain" valueReference="28" causality="output" variability="continuous"
      description="Largest total compressive strain -dU/dx so far at any node and grid time (elastic and viscous parts; with gravityPreload the static part too); the model assumes small strains (strainLimit)"/>
    <Float64 name="peakStrainPosition" valueReference="29" causality="output" variability="continuous"
      declaredType="Length" description="Distance from the hip where peakStrain occurred"/>
    <Float64 name="peakStrainTime" valueReference="30" causality="output" variability="continuous"
      declaredType="Time" description="Time of peakStrain"/>
    <Float64 name="strainLimit" valueReference="31" causality="parameter" variability="tunable"
      start="0.1" description="Total compressive strain above which the small-strain model is not valid (validityExceeded), > 0"/>
    <Float64 name="lumbarLoad" valueReference="32" causality="output" variability="continuous"
      declaredType="Force" description="Total compressive force on the pelvis, hipForce + carriedMass * 9.80665 (the 1 g weight included), positive in compression"/>
    <Float64 name="peakLumbarLoad" valueReference="33" causality="output" variability="continuous"
      declaredType="Force" description="Largest lumbarLoad so far (grid times and communication points)"/>
    <Float64 name="lumbarLoadLimit" valueReference="34" causality="parameter" variability="tunable"
      declaredType="Force" start="6672"
      description="Limit of lumbarLoad for lumbarLoadExceeded, > 0 (default 1500 lbf, 14 CFR 25.562)"/>
    <Int32 name="materialCode" valueReference="38" causality="parameter" variability="fixed"
      start="0" min="0" max="3"
      description="The material as an integer for hosts that drop Enumeration variables: 0 = as material, else 1 = Elastic, 2 = Maxwell, 3 = StandardLinearSolid (then it decides)"/>
    <Boolean name="validityExceeded" valueReference="35" causality="output" variability="discrete"
      description="True once the total strain passed strainLimit or the internal step stopped resolving the relaxation time (stays true until a reset): the response is outside the model's validity range"/>
    <Boolean name="lumbarLoadExceeded" valueReference="36" causality="output" variability="discrete"
      description="True once peakLumbarLoad passed lumbarLoadLimit (stays true until a reset)"/>
    <Boolean name="relaxationUnresolved" valueReference="42" causality="output" variability="discrete"
      description="True once the internal step was not well below the dashpot's relaxation time (more cells needed; stays true until a reset): one of the two reasons for validityExceeded, the other being the strain"/>
    <Boolean name="gravityPreload" valueReference="37" causality="parameter" variability="fixed"
      start="false"
      description="Gravity acts on the rod and the head from the static 1 g state (the occupant seated); stresses and strains are then totals. Elastic and StandardLinearSolid only (the Maxwell rod has no static state)"/>
    <Boolean name="rateDependentViscosity" valueReference="39" causality="parameter" variability="fixed"
      start="false"
      description="True: the Maxwell dashpot's viscosity falls with its strain rate r (the Cross law viscosity / (1 + (|r| / halfViscosityStrainRate)^viscosityRateExponent)); false: the linear dashpot (Maxwell and StandardLinearSolid, the latter's Maxwell arm; a free head only)"/>
    <Float64 name="halfViscosityStrainRate" valueReference="40" causality="parameter" variability="fixed"
      declaredType="StrainRate" start="1" min="1e-06" max="1e+15"
      description="The dashpot strain rate at which the rate-dependent viscosity has fallen to half, 1e-6 ... 1e15 1/s"/>
    <Float64 name="viscosityRateExponent" valueReference="41" causality="parameter" variability="fixed"
      start="0.5" min="0.05" max="0.9"
      description="The exponent n of the rate-dependent viscosity, 0.05 ... 0.9 (below 1 the dashpot's stress grows without bound with its rate)"/>
    <Float64 name="stress" valueReference="100" causality="output" variability="continuous"
      declaredType="Stress" description="Stress at x = 0, L/10, ..., L (negative in compression); FMI 2.0: stress[1] ... stress[11]">
      <Dimension start="11"/>
    </Float64>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="17" dependencies=""/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="35" dependencies=""/>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="42" dependencies=""/>
    <Output valueReference="100" dependencies=""/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="14"/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="16"/>
    <InitialUnknown valueReference="17"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="19"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="27"/>
    <InitialUnknown valueReference="28"/>
    <InitialUnknown valueReference="29"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="32"/>
    <InitialUnknown valueReference="33"/>
    <InitialUnknown valueReference="35"/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="100"/>
  </ModelStructure>

  <!-- Read by fmu-build for the generated FMI 2.0 description: fmi2SetRealInputDerivatives (order 1)
       is supported. FMI 3.0 has no input derivatives; its input is held. -->
  <Annotations>
    <Annotation type="fmu-build">fmi2.canInterpolateInputs=true</Annotation>
  </Annotations>
</fmiModelDescription>
