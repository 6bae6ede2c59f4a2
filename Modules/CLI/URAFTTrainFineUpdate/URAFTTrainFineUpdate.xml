<?xml version="1.0" encoding="utf-8"?>
<executable>
  <category>Registration.U-RAFT</category>
  <title>U-RAFT Fine Update Training</title>
  <description><![CDATA[Gives a U-RAFT model its fine update, a learned correction of the network's field at the images' own resolution: pairs with a known answer (simulated breathing sequences, and recorded frames warped by known smooth fields as URAFTBenchmark warps them) are registered by the network, and the fine update learns what the field misses, by RAFT's sequence loss against the truth.]]></description>
  <version>0.1.0</version>
  <documentation-url>https://github.com/uraft/uraft/blob/main/Docs/Training.md</documentation-url>
  <license>BSD-3-Clause</license>
  <contributor>U-RAFT developers</contributor>
  <acknowledgements><![CDATA[The supervised sequence loss follows RAFT: Teed and Deng, ECCV 2020.]]></acknowledgements>
  <parameters>
    <label>Training</label>
    <description><![CDATA[Data, the model to extend and the model to write]]></description>
    <file fileExtensions=".pt">
      <name>outputModel</name>
      <label>Output model</label>
      <longflag>outputModel</longflag>
      <channel>output</channel>
      <description><![CDATA[The input model with its trained fine update]]></description>
    </file>
    <file multiple="true" fileExtensions=".mha,.mhd,.nrrd,.nii,.nii.gz,.mp4,.avi">
      <name>trainingSequences</name>
      <label>Training sequences</label>
      <longflag>trainingSequences</longflag>
      <channel>input</channel>
      <description><![CDATA[2D+t recordings whose frames are warped into pairs; repeat the flag for several]]></description>
    </file>
    <file fileExtensions=".pt">
      <name>model</name>
      <label>Registration model</label>
      <longflag>model</longflag>
      <channel>input</channel>
      <description><![CDATA[The U-RAFT model whose network registers the pairs and is extended (default: the shipped one)]]></description>
    </file>
    <double>
      <name>simulatedFraction</name>
      <label>Simulated share</label>
      <longflag>simulatedFraction</longflag>
      <description><![CDATA[Share of pairs from simulated breathing at 0.2 mm (1 when no sequence is given)]]></description>
      <default>0.5</default>
      <constraints><minimum>0</minimum><maximum>1</maximum></constraints>
    </double>
    <double>
      <name>maximumDisplacement</name>
      <label>Largest displacement (px)</label>
      <longflag>maximumDisplacement</longflag>
      <description><![CDATA[Largest magnitude of the known field of a recorded frame, pixels of the pair]]></description>
      <default>6</default>
      <constraints><minimum>0.5</minimum></constraints>
    </double>
    <double>
      <name>correlationLength</name>
      <label>Correlation length (px)</label>
      <longflag>correlationLength</longflag>
      <description><![CDATA[Smoothness of the known field of a recorded frame, pixels of the pair]]></description>
      <default>48</default>
      <constraints><minimum>4</minimum></constraints>
    </double>
    <integer>
      <name>pairs</name>
      <label>Training pairs</label>
      <longflag>pairs</longflag>
      <description><![CDATA[Registered pairs to learn from]]></description>
      <default>1000</default>
      <constraints><minimum>1</minimum></constraints>
    </integer>
    <integer>
      <name>validationPairs</name>
      <label>Validation pairs</label>
      <longflag>validationPairs</longflag>
      <description><![CDATA[Further pairs, drawn the same way, on which the final error is reported]]></description>
      <default>40</default>
      <constraints><minimum>0</minimum></constraints>
    </integer>
    <integer>
      <name>pairSize</name>
      <label>Pair size</label>
      <longflag>pairSize</longflag>
      <description><![CDATA[Square pairs, pixels (a multiple of 8): the simulated frames, and the recorded frames' imaged areas shrunk to it]]></description>
      <default>256</default>
      <constraints><minimum>32</minimum></constraints>
    </integer>
    <integer>
      <name>cropSize</name>
      <label>Crop size</label>
      <longflag>cropSize</longflag>
      <description><![CDATA[Square crops of the pairs that a step learns from, pixels]]></description>
      <default>128</default>
      <constraints><minimum>24</minimum></constraints>
    </integer>
    <double>
      <name>networkScale</name>
      <label>Network scale</label>
      <longflag>networkScale</longflag>
      <description><![CDATA[Fraction of the pairs' resolution at which the network registers them: that of the registration that will use the model (0.5, the automatic scale before a fine update)]]></description>
      <default>0.5</default>
      <constraints><minimum>0.05</minimum><maximum>1</maximum></constraints>
    </double>
    <integer>
      <name>fineIterations</name>
      <label>Fine iterations</label>
      <longflag>fineIterations</longflag>
      <description><![CDATA[Iterations of the fine update, in training and as the model's default]]></description>
      <default>4</default>
      <constraints><minimum>1</minimum><maximum>16</maximum></constraints>
    </integer>
    <integer>
      <name>steps</name>
      <label>Steps</label>
      <longflag>steps</longflag>
      <description><![CDATA[Optimisation steps]]></description>
      <default>8000</default>
      <constraints><minimum>1</minimum></constraints>
    </integer>
    <integer>
      <name>batchSize</name>
      <label>Batch size</label>
      <longflag>batchSize</longflag>
      <description><![CDATA[Crops per step]]></description>
      <default>8</default>
      <constraints><minimum>1</minimum></constraints>
    </integer>
    <double>
      <name>learningRate</name>
      <label>Learning rate</label>
      <longflag>learningRate</longflag>
      <description><![CDATA[Adam's initial rate, decayed to zero along a cosine]]></description>
      <default>0.0005</default>
      <constraints><minimum>0</minimum></constraints>
    </double>
    <integer>
      <name>seed</name>
      <label>Seed</label>
      <longflag>seed</longflag>
      <description><![CDATA[Seed of the weights, the pairs and the batches]]></description>
      <default>1</default>
      <constraints><minimum>0</minimum></constraints>
    </integer>
    <integer>
      <name>threads</name>
      <label>Threads</label>
      <longflag>threads</longflag>
      <description><![CDATA[Threads of LibTorch; 0 uses every core]]></description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>256</maximum></constraints>
    </integer>
    <double>
      <name>networkError</name>
      <label>Network error (px)</label>
      <description><![CDATA[Mean end-point error of the network's fields on the validation pairs, pixels]]></description>
      <channel>output</channel>
    </double>
    <double>
      <name>validationError</name>
      <label>Validation error (px)</label>
      <description><![CDATA[The same after the trained fine update, pixels]]></description>
      <channel>output</channel>
    </double>
  </parameters>
</executable>
