<?xml version="1.0" encoding="UTF-8"?>
<!--
  EjectionSeat: the one source of truth for both versions of this FMU. build.rs (through
  crates/fmu-build) reads this FMI 3.0 description, checks it, generates the Rust variable table
  and derives the FMI 2.0 description.
  instantiationToken is the hash of this file with the token's own value left empty; after editing,
  the build fails and prints the new token to paste here.
  Every quantity is measured from the 1 g rest state (as in ViscoelasticSpine, which has no gravity
  either): accelerations are kinematic (0 at rest), forces are beyond their rest values, except the
  thrusts, which are absolute (the rest weight is subtracted inside).
  phase: 0 = held on the rails' stop, 1 = catapult stroke, 2 = rocket sustainer, 3 = ballistic.
-->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="EjectionSeat"
  instantiationToken="{fde2cbfa-db2e-2730-775e-0084e01333e2}"
  description="Ejection seat for the ViscoelasticSpine FMU: gas catapult (prescribed thrust over a stroke), optional rocket sustainer, seat and occupant masses, seat cushion (spring and damper) between seat pan and pelvis; input: the spine's hip load"
  author="ViscoelasticSpine developers"
  version="0.1.0"
  copyright="Copyright (c) 2026 ViscoelasticSpine developers"
  license="MIT"
  generationTool="ViscoelasticSpine fmu-build"
  variableNamingConvention="structured">

  <CoSimulation
    modelIdentifier="EjectionSeat"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    maxOutputDerivativeOrder="0"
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
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="ft/s" factor="3.280839895013123"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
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
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="kN/m" factor="0.001"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <Float64Type name="Time" quantity="Time" unit="s" displayUnit="ms"/>
    <Float64Type name="Acceleration" quantity="Acceleration" unit="m/s2" displayUnit="g"/>
    <Float64Type name="Length" quantity="Length" unit="m"/>
    <Float64Type name="Velocity" quantity="Velocity" unit="m/s"/>
    <Float64Type name="Mass" quantity="Mass" unit="kg"/>
    <Float64Type name="Force" quantity="Force" unit="N" displayUnit="kN"/>
    <Float64Type name="Stiffness" quantity="TranslationalSpringConstant" unit="N/m" displayUnit="kN/m"/>
    <Float64Type name="Damping" quantity="TranslationalDampingConstant" unit="N.s/m"/>
    <Float64Type name="AngularFrequency" quantity="AngularFrequency" unit="rad/s"/>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="Refused values and discarded steps"/>
    <Category name="logStatusError" description="Errors: illegal calls, bad arguments, invalid parameters"/>
    <Category name="logCalls" description="Trace of the FMI calls"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="0.5" stepSize="0.0001"/>

  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"
      declaredType="Time" description="Time since the catapult fired"/>
    <Float64 name="hipForce" valueReference="1" causality="input" variability="continuous"
      declaredType="Force" start="0"
      description="Load of the spine on the pelvis beyond its 1 g rest load, positive in compression (ViscoelasticSpine's hipForce); held over each communication step"/>
    <Float64 name="seatMass" valueReference="2" causality="parameter" variability="fixed"
      declaredType="Mass" start="80" description="Mass of the seat, > 0"/>
    <Float64 name="occupantMass" valueReference="3" causality="parameter" variability="fixed"
      declaredType="Mass" start="45" description="Mass of the occupant moving with the pelvis, without the spine (whose mass rho*A*L the spine FMU carries), > 0"/>
    <Float64 name="spineMass" valueReference="4" causality="parameter" variability="fixed"
      declaredType="Mass" start="29.97287376" description="Mass rho*A*L of the spine FMU (default: its defaults), >= 0; only its weight enters the seat's equations"/>
    <Float64 name="cushionStiffness" valueReference="5" causality="parameter" variability="fixed"
      declaredType="Stiffness" start="400000" description="Seat cushion spring between seat pan and pelvis, > 0"/>
    <Float64 name="cushionDamping" valueReference="6" causality="parameter" variability="fixed"
      declaredType="Damping" start="2000" description="Seat cushion damper between seat pan and pelvis, >= 0"/>
    <Float64 name="catapultThrust" valueReference="7" causality="parameter" variability="fixed"
      declaredType="Force" start="26300" description="Catapult thrust at the end of its rise (absolute), > 0"/>
    <Float64 name="catapultRiseTime" valueReference="8" causality="parameter" variability="fixed"
      declaredType="Time" start="0.1" description="Rise time of the catapult thrust T(t) = T (1 - cos(pi t / riseTime)) / 2, > 0"/>
    <Float64 name="catapultStroke" valueReference="9" causality="parameter" variability="fixed"
      declaredType="Length" start="1.07" description="Catapult stroke: seat travel until separation, > 0"/>
    <Float64 name="rocketThrust" valueReference="10" causality="parameter" variability="fixed"
      declaredType="Force" start="20000" description="Rocket sustainer thrust (absolute) from the end of the stroke, >= 0"/>
    <Float64 name="rocketBurnTime" valueReference="11" causality="parameter" variability="fixed"
      declaredType="Time" start="0.25" description="Rocket burn time, >= 0 (0: no rocket)"/>
    <Float64 name="systemWeight" valueReference="12" causality="calculatedParameter" variability="fixed"
      declaredType="Force" description="Weight of seat, occupant and spine, (seatMass + occupantMass + spineMass) g, carried by the rails at rest"/>
    <Float64 name="cushionFrequency" valueReference="13" causality="calculatedParameter" variability="fixed"
      declaredType="AngularFrequency" description="Natural frequency of seat and pelvis on the cushion, sqrt(cushionStiffness / reduced mass)"/>
    <Float64 name="internalStepSize" valueReference="14" causality="calculatedParameter" variability="fixed"
      declaredType="Time" description="Largest sub-step of the fourth-order Runge-Kutta integrator"/>
    <Float64 name="hipAcceleration" valueReference="20" causality="output" variability="continuous"
      declaredType="Acceleration" description="Kinematic acceleration of the pelvis, positive upward, 0 at rest (ViscoelasticSpine's baseAcceleration)"/>
    <Float64 name="seatAcceleration" valueReference="21" causality="output" variability="continuous"
      declaredType="Acceleration" description="Kinematic acceleration of the seat, positive upward, 0 at rest"/>
    <Float64 name="seatVelocity" valueReference="22" causality="output" variability="continuous"
      declaredType="Velocity" description="Velocity of the seat along the rails"/>
    <Float64 name="seatDisplacement" valueReference="23" causality="output" variability="continuous"
      declaredType="Length" description="Displacement of the seat from rest along the rails"/>
    <Float64 name="stroke" valueReference="24" causality="output" variability="continuous"
      declaredType="Length" description="Catapult stroke travelled: the seat displacement, at most catapultStroke"/>
    <Float64 name="hipVelocity" valueReference="25" causality="output" variability="continuous"
      declaredType="Velocity" description="Velocity of the pelvis"/>
    <Float64 name="hipDisplacement" valueReference="26" causality="output" variability="continuous"
      declaredType="Length" description="Displacement of the pelvis from rest"/>
    <Float64 name="cushionCompression" valueReference="27" causality="output" variability="continuous"
      declaredType="Length" description="Compression of the cushion beyond rest, seatDisplacement - hipDisplacement"/>
    <Float64 name="cushionForce" valueReference="28" causality="output" variability="continuous"
      declaredType="Force" description="Cushion force beyond its rest load, positive in compression"/>
    <Float64 name="thrust" valueReference="29" causality="output" variability="continuous"
      declaredType="Force" description="Propulsive force acting now: catapult, rocket, or 0 (absolute)"/>
    <Float64 name="liftOffTime" valueReference="30" causality="output" variability="discrete"
      declaredType="Time" description="Time the seat left the rails' stop (0 before)"/>
    <Float64 name="exitTime" valueReference="31" causality="output" variability="discrete"
      declaredType="Time" description="Time the seat reached the end of the catapult stroke (0 before)"/>
    <Float64 name="exitVelocity" valueReference="32" causality="output" variability="discrete"
      declaredType="Velocity" description="Seat velocity at the end of the catapult stroke (0 before)"/>
    <Int32 name="phase" valueReference="33" causality="output" variability="discrete"
      description="0 = held on the stop, 1 = catapult, 2 = rocket, 3 = ballistic"/>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="26" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="31" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="14"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="26"/>
    <InitialUnknown valueReference="27"/>
    <InitialUnknown valueReference="28"/>
    <InitialUnknown valueReference="29"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="31"/>
    <InitialUnknown valueReference="32"/>
    <InitialUnknown valueReference="33"/>
  </ModelStructure>
</fmiModelDescription>
