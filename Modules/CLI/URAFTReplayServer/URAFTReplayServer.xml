<?xml version="1.0" encoding="utf-8"?>
<executable>
  <category>Ultrasound.U-RAFT</category>
  <title>Replay Server</title>
  <description><![CDATA[Replays a recorded 2D+t sequence as an OpenIGTLink server, one IMAGE message a frame at the recorded rate, as PLUS's saved-data source does, for live modules and their tests.]]></description>
  <version>0.1.0</version>
  <documentation-url>https://example.org/uraft/modules/URAFTReplayServer</documentation-url>
  <license>BSD-3-Clause</license>
  <contributor>U-RAFT project</contributor>
  <acknowledgements><![CDATA[Frames travel through OpenIGTLink (Tokuda et al., 2009).]]></acknowledgements>

  <parameters>
    <label>Replay</label>
    <description><![CDATA[The sequence and how it is sent.]]></description>
    <image>
      <name>inputSequence</name>
      <label>Sequence</label>
      <description><![CDATA[The 2D+t sequence to replay (PLUS .igs.mha with time stamps, a 3-D volume, a video).]]></description>
      <channel>input</channel>
      <longflag>inputSequence</longflag>
    </image>
    <integer>
      <name>port</name>
      <label>Port</label>
      <description><![CDATA[The port on which the frames are served.]]></description>
      <longflag>port</longflag>
      <default>18944</default>
      <constraints>
        <minimum>1</minimum>
        <maximum>65535</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <double>
      <name>frameRate</name>
      <label>Frame rate (frames/s)</label>
      <description><![CDATA[Frames sent per second; 0 keeps the recording's time stamps.]]></description>
      <longflag>frameRate</longflag>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>10000</maximum>
        <step>1</step>
      </constraints>
    </double>
    <boolean>
      <name>loop</name>
      <label>Loop</label>
      <description><![CDATA[Start again from the first frame after the last, with time stamps that keep increasing.]]></description>
      <longflag>loop</longflag>
      <default>false</default>
    </boolean>
    <string>
      <name>device</name>
      <label>Device name</label>
      <description><![CDATA[The device name of the IMAGE messages.]]></description>
      <longflag>device</longflag>
      <default>Image</default>
    </string>
    <double>
      <name>waitSeconds</name>
      <label>Wait for a client (s)</label>
      <description><![CDATA[How long to wait for a client to connect before giving up.]]></description>
      <longflag>waitSeconds</longflag>
      <default>60</default>
      <constraints>
        <minimum>0.1</minimum>
        <maximum>86400</maximum>
        <step>1</step>
      </constraints>
    </double>
    <integer>
      <name>framesSent</name>
      <label>Frames sent</label>
      <channel>output</channel>
      <description><![CDATA[IMAGE messages sent.]]></description>
    </integer>
  </parameters>
</executable>
