<?xml version="1.0" encoding="utf-8"?>
<executable>
  <category>Registration.U-RAFT</category>
  <title>U-RAFT Confidence Training</title>
  <description><![CDATA[Trains the network that gives a registration its per-pixel confidence: pairs with a known answer (simulated pairs, and recorded frames warped by random smooth flows) are registered forward and backward by the U-RAFT pipeline, with each of the given field refinements in turn, and the network learns the expected end-point error from what the registration leaves, by the negative log-likelihood of the true errors.]]></description>
  <version>0.1.0</version>
  <documentation-url>https://github.com/uraft/uraft/blob/main/Docs/Training.md</documentation-url>
  <license>BSD-3-Clause</license>
  <contributor>U-RAFT developers</contributor>
  <acknowledgements><![CDATA[The learned error scale follows SEA-RAFT: Wang, Lipson and Deng, ECCV 2024.]]></acknowledgements>
  <parameters>
    <label>Training</label>
    <description><![CDATA[Data, registration and the confidence model to write]]></description>
    <file fileExtensions=".pt">
      <name>outputModel</name>
      <label>Output confidence model</label>
      <longflag>outputModel</longflag>
      <channel>output</channel>
      <description><![CDATA[The trained confidence model file]]></description>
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
      <description><![CDATA[The U-RAFT model whose pipeline registers the pairs (default: the shipped one)]]></description>
    </file>
    <string-vector>
      <name>fieldRefinements</name>
      <label>Field refinements</label>
      <longflag>fieldRefinements</longflag>
      <description><![CDATA[The pipeline's field refinements (auto, dis, none) that register the pairs, taken in turn pair by pair, so that the model learns the errors of each]]></description>
      <default>dis,auto</default>
    </string-vector>
    <double>
      <name>simulatedFraction</name>
      <label>Simulated share</label>
      <longflag>simulatedFraction</longflag>
      <description><![CDATA[Share of simulated pairs (1 when no sequence is given)]]></description>
      <default>0.5</default>
      <constraints><minimum>0</minimum><maximum>1</maximum></constraints>
    </double>
    <integer>
      <name>pairs</name>
      <label>Training pairs</label>
      <longflag>pairs</longflag>
      <description><![CDATA[Registered pairs to learn from]]></description>
      <default>400</default>
      <constraints><minimum>1</minimum></constraints>
    </integer>
    <integer>
      <name>validationPairs</name>
      <label>Validation pairs</label>
      <longflag>validationPairs</longflag>
      <description><![CDATA[Further pairs, drawn the same way, on which the final loss is reported]]></description>
      <default>40</default>
      <constraints><minimum>0</minimum></constraints>
    </integer>
    <integer>
      <name>cropSize</name>
      <label>Crop size</label>
      <longflag>cropSize</longflag>
      <description><![CDATA[Square pairs, pixels (a multiple of 8)]]></description>
      <default>192</default>
      <constraints><minimum>32</minimum></constraints>
    </integer>
    <integer>
      <name>steps</name>
      <label>Steps</label>
      <longflag>steps</longflag>
      <description><![CDATA[Optimisation steps]]></description>
      <default>2000</default>
      <constraints><minimum>1</minimum></constraints>
    </integer>
    <integer>
      <name>batchSize</name>
      <label>Batch size</label>
      <longflag>batchSize</longflag>
      <description><![CDATA[Pairs per step]]></description>
      <default>8</default>
      <constraints><minimum>1</minimum></constraints>
    </integer>
    <double>
      <name>learningRate</name>
      <label>Learning rate</label>
      <longflag>learningRate</longflag>
      <description><![CDATA[Adam's initial rate, decayed linearly to a tenth]]></description>
      <default>0.001</default>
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
      <description><![CDATA[Threads of LibTorch and of the registration; 0 uses every core]]></description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>256</maximum></constraints>
    </integer>
    <double>
      <name>validationLoss</name>
      <label>Validation loss</label>
      <description><![CDATA[The negative log-likelihood of the validation pairs' errors (lower is better)]]></description>
      <channel>output</channel>
    </double>
    <double>
      <name>meanError</name>
      <label>Mean error (px)</label>
      <description><![CDATA[Mean true end-point error of the registrations learned from, pixels]]></description>
      <channel>output</channel>
    </double>
  </parameters>
</executable>
