#ifndef uraftTestModule_h
#define uraftTestModule_h

#include "uraftScopedTemporaryFolder.h"

// A realistic module description using every parameter kind the library knows.
inline constexpr const char * TestModuleXML = R"XML(<?xml version="1.0" encoding="utf-8"?>
<executable>
  <category>Registration.Ultrasound</category>
  <title>Test Registration</title>
  <description><![CDATA[Registers a moving 2D ultrasound frame
    to a fixed one & reports the residual error.]]></description>
  <version>1.2.3</version>
  <documentation-url>https://example.org/uraft</documentation-url>
  <license>Apache 2.0</license>
  <contributor>U-RAFT</contributor>
  <acknowledgements>Built on RAFT.</acknowledgements>
  <parameters>
    <label>Input/Output</label>
    <description>Images and results.</description>
    <image type="scalar" fileExtensions=".mha,.nrrd">
      <name>fixedImage</name>
      <label>Fixed image</label>
      <description>Reference frame.</description>
      <channel>input</channel>
      <index>0</index>
    </image>
    <image>
      <name>movingImage</name>
      <label>Moving image</label>
      <channel>input</channel>
      <index>1</index>
    </image>
    <transform type="nonlinear" reference="fixedImage">
      <name>outputTransform</name>
      <description>Displacement field.</description>
      <channel>output</channel>
      <flag>t</flag>
      <longflag>outputTransform</longflag>
    </transform>
    <image type="vector">
      <name>warpedImage</name>
      <channel>output</channel>
      <longflag>--warped</longflag>
    </image>
    <file fileExtensions=".pt" multiple="true">
      <name>checkpoints</name>
      <channel>input</channel>
      <longflag>checkpoint</longflag>
    </file>
    <directory>
      <name>workDirectory</name>
      <channel>output</channel>
      <longflag>workDirectory</longflag>
    </directory>
    <table fileExtensions=".csv,.tsv">
      <name>metricsTable</name>
      <channel>output</channel>
      <longflag>metrics</longflag>
    </table>
    <geometry>
      <name>surface</name>
      <channel>input</channel>
      <longflag>surface</longflag>
    </geometry>
  </parameters>
  <parameters advanced="true">
    <label>Network</label>
    <description>RAFT settings.</description>
    <integer>
      <name>iterations</name>
      <description>Refinement iterations.</description>
      <flag>-i</flag>
      <longflag>iterations</longflag>
      <default>12</default>
      <constraints><minimum>1</minimum><maximum>64</maximum><step>1</step></constraints>
    </integer>
    <float>
      <name>smoothness</name>
      <longflag>smoothness</longflag>
      <default>0.5</default>
      <constraints><minimum>0</minimum></constraints>
    </float>
    <double>
      <name>learningRate</name>
      <longflag>learningRate</longflag>
    </double>
    <boolean>
      <name>useGPU</name>
      <longflag>gpu</longflag>
      <flag>g</flag>
    </boolean>
    <boolean>
      <name>normalize</name>
      <longflag>normalize</longflag>
      <default>true</default>
    </boolean>
    <string>
      <name>device</name>
      <longflag>device</longflag>
      <default>cpu</default>
    </string>
    <point multiple="false">
      <name>seed</name>
      <longflag>seed</longflag>
      <default>0,0,0</default>
    </point>
    <region>
      <name>roi</name>
      <longflag>roi</longflag>
    </region>
    <integer-vector>
      <name>patchSize</name>
      <longflag>patchSize</longflag>
      <default>64,64</default>
      <constraints><minimum>8</minimum></constraints>
    </integer-vector>
    <float-vector>
      <name>spacing</name>
      <longflag>spacing</longflag>
    </float-vector>
    <double-vector>
      <name>weights</name>
      <longflag>weights</longflag>
      <default>1.0, 0.5</default>
    </double-vector>
    <string-vector>
      <name>labels</name>
      <longflag>labels</longflag>
    </string-vector>
    <string-enumeration>
      <name>mode</name>
      <longflag>mode</longflag>
      <default>unsupervised</default>
      <element>unsupervised</element>
      <element>supervised</element>
    </string-enumeration>
    <integer-enumeration>
      <name>levels</name>
      <longflag>levels</longflag>
      <default>2</default>
      <element>1</element>
      <element>2</element>
      <element>4</element>
    </integer-enumeration>
    <float-enumeration>
      <name>scale</name>
      <longflag>scale</longflag>
      <default>0.5</default>
      <element>0.25</element>
      <element>0.5</element>
    </float-enumeration>
    <double-enumeration>
      <name>gamma</name>
      <longflag>gamma</longflag>
      <default>0.8</default>
      <element>0.8</element>
      <element>0.9</element>
    </double-enumeration>
  </parameters>
  <parameters>
    <label>Results</label>
    <double>
      <name>meanDisplacement</name>
      <description>Mean displacement in mm.</description>
      <channel>output</channel>
    </double>
    <integer>
      <name>frameCount</name>
      <channel>output</channel>
    </integer>
  </parameters>
</executable>
)XML";

#endif
