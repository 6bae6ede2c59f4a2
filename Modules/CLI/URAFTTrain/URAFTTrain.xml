<?xml version="1.0" encoding="utf-8"?>
<executable>
  <category>Registration.U-RAFT</category>
  <title>U-RAFT Training</title>
  <description><![CDATA[Trains a U-RAFT network without labels: the cyclic multi-scale SSIM loss through a spatial transformer plus flow smoothness, over the GRU iterations. Training pairs come from recorded 2D+t ultrasound sequences (consecutive frames at several gaps, both directions) and from the project's B-mode simulator; validation end-point error is measured on held-out simulated pairs with known motion.]]></description>
  <version>0.1.0</version>
  <documentation-url>https://github.com/uraft/uraft/blob/main/Docs/Training.md</documentation-url>
  <license>BSD-3-Clause</license>
  <contributor>U-RAFT developers</contributor>
  <acknowledgements><![CDATA[RAFT: Teed and Deng, ECCV 2020. MS-SSIM: Wang, Simoncelli and Bovik, 2003.]]></acknowledgements>
  <parameters>
    <label>Data</label>
    <description><![CDATA[Training data and the model to write]]></description>
    <file fileExtensions=".pt">
      <name>outputModel</name>
      <label>Output model</label>
      <longflag>outputModel</longflag>
      <channel>output</channel>
      <description><![CDATA[Trained model file (weights and metadata)]]></description>
    </file>
    <string-enumeration>
      <name>weightStorage</name>
      <label>Weight storage</label>
      <longflag>weightStorage</longflag>
      <description><![CDATA[How the output model stores its weights: float32, or float16 for a file of half the size (loaded as float32; checkpoints stay float32)]]></description>
      <default>float32</default>
      <element>float32</element>
      <element>float16</element>
    </string-enumeration>
    <file multiple="true" fileExtensions=".mha,.mhd,.nrrd,.nii,.nii.gz,.mp4,.avi">
      <name>trainingSequences</name>
      <label>Training sequences</label>
      <longflag>trainingSequences</longflag>
      <channel>input</channel>
      <description><![CDATA[2D+t sequences (PLUS .igs.mha, 3-D .mha/.nrrd, .mp4/.avi); repeat the flag for several]]></description>
    </file>
    <double>
      <name>simulatedFraction</name>
      <label>Simulated share</label>
      <longflag>simulatedFraction</longflag>
      <description><![CDATA[Share of batches drawn from the simulator (1 when no sequence is given)]]></description>
      <default>0.5</default>
      <constraints><minimum>0</minimum><maximum>1</maximum></constraints>
    </double>
    <integer>
      <name>cropSize</name>
      <label>Crop size</label>
      <longflag>cropSize</longflag>
      <description><![CDATA[Square training crops, pixels (a multiple of 8; MS-SSIM uses 4 scales below 161 px)]]></description>
      <default>128</default>
      <constraints><minimum>64</minimum><maximum>512</maximum></constraints>
    </integer>
    <integer>
      <name>maximumFrameGap</name>
      <label>Largest frame gap</label>
      <longflag>maximumFrameGap</longflag>
      <description><![CDATA[Pairs of recorded frames are 1 to this many frames apart]]></description>
      <default>3</default>
      <constraints><minimum>1</minimum><maximum>50</maximum></constraints>
    </integer>
    <file fileExtensions=".pt">
      <name>dataset</name>
      <label>Training data set</label>
      <longflag>dataset</longflag>
      <channel>input</channel>
      <description><![CDATA[Trains on a data set written by --exportDataset in place of the sequences and the simulator (the only data of the network-only build)]]></description>
    </file>
    <file fileExtensions=".pt">
      <name>exportDataset</name>
      <label>Export data set</label>
      <longflag>exportDataset</longflag>
      <channel>output</channel>
      <description><![CDATA[Writes the training pairs (the sequences, simulated pairs and validation pairs) as tensors to this file and trains nothing]]></description>
    </file>
    <integer>
      <name>exportSimulatedPairs</name>
      <label>Exported simulated pairs</label>
      <longflag>exportSimulatedPairs</longflag>
      <description><![CDATA[Simulated pairs written by --exportDataset (about 128 kB each at 128 px)]]></description>
      <default>2048</default>
      <constraints><minimum>0</minimum><maximum>1000000</maximum></constraints>
    </integer>
  </parameters>
  <parameters>
    <label>Network and optimisation</label>
    <description><![CDATA[Variant, schedule and loss]]></description>
    <file fileExtensions=".pt">
      <name>initialModel</name>
      <label>Initial model</label>
      <longflag>initialModel</longflag>
      <channel>input</channel>
      <description><![CDATA[Start from this model's weights (fine-tuning or continued training, with a fresh schedule) instead of random ones; its variant replaces --variant]]></description>
    </file>
    <string-enumeration>
      <name>variant</name>
      <label>Variant</label>
      <longflag>variant</longflag>
      <description><![CDATA[RAFT small (1.0 M parameters) or full (5.3 M)]]></description>
      <default>small</default>
      <element>small</element>
      <element>full</element>
    </string-enumeration>
    <integer>
      <name>steps</name>
      <label>Steps</label>
      <longflag>steps</longflag>
      <description><![CDATA[Optimisation steps]]></description>
      <default>2000</default>
      <constraints><minimum>1</minimum><maximum>10000000</maximum></constraints>
    </integer>
    <integer>
      <name>batchSize</name>
      <label>Batch size</label>
      <longflag>batchSize</longflag>
      <description><![CDATA[Pairs per step]]></description>
      <default>4</default>
      <constraints><minimum>1</minimum><maximum>256</maximum></constraints>
    </integer>
    <integer>
      <name>iterations</name>
      <label>Training iterations</label>
      <longflag>iterations</longflag>
      <description><![CDATA[GRU refinement iterations per training forward pass]]></description>
      <default>6</default>
      <constraints><minimum>1</minimum><maximum>32</maximum></constraints>
    </integer>
    <integer>
      <name>modelIterations</name>
      <label>Inference iterations</label>
      <longflag>modelIterations</longflag>
      <description><![CDATA[Default refinement iterations recorded in the model for inference and validation]]></description>
      <default>12</default>
      <constraints><minimum>1</minimum><maximum>64</maximum></constraints>
    </integer>
    <double>
      <name>learningRate</name>
      <label>Peak learning rate</label>
      <longflag>learningRate</longflag>
      <description><![CDATA[Peak of the one-cycle schedule (AdamW)]]></description>
      <default>0.0004</default>
      <constraints><minimum>0</minimum><maximum>1</maximum></constraints>
    </double>
    <double>
      <name>weightDecay</name>
      <label>Weight decay</label>
      <longflag>weightDecay</longflag>
      <description><![CDATA[AdamW weight decay]]></description>
      <default>0.0001</default>
    </double>
    <double>
      <name>gradientClip</name>
      <label>Gradient clip</label>
      <longflag>gradientClip</longflag>
      <description><![CDATA[Largest gradient norm]]></description>
      <default>1.0</default>
    </double>
    <double>
      <name>smoothnessWeight</name>
      <label>Smoothness weight</label>
      <longflag>smoothnessWeight</longflag>
      <description><![CDATA[Weight of first-order flow smoothness relative to 1 - MS-SSIM]]></description>
      <default>0.05</default>
      <constraints><minimum>0</minimum><maximum>100</maximum></constraints>
    </double>
    <double>
      <name>censusWeight</name>
      <label>Census weight</label>
      <longflag>censusWeight</longflag>
      <description><![CDATA[Weight of the census loss (UFlow's, robust to speckle and gain changes) beside MS-SSIM, on the pixels the flow keeps in the frame; 0 disables it]]></description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>100</maximum></constraints>
    </double>
    <double>
      <name>edgeAwareness</name>
      <label>Edge awareness</label>
      <longflag>edgeAwareness</longflag>
      <description><![CDATA[Edge-aware smoothness exp(-a |grad I|); 0 disables]]></description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>1000</maximum></constraints>
    </double>
    <boolean>
      <name>cyclicLoss</name>
      <label>Cyclic loss</label>
      <longflag>cyclicLoss</longflag>
      <description><![CDATA[Add the moving-image cycle of the U-RAFT loss (--cyclicLoss=false for the fixed-image term only)]]></description>
      <default>true</default>
    </boolean>
    <double>
      <name>perturbedStartFraction</name>
      <label>Perturbed-start fraction</label>
      <longflag>perturbedStartFraction</longflag>
      <description><![CDATA[Share of training pairs whose refinement starts from a random smooth flow instead of zero, so that the network learns to correct a warm start (as sequences give it) rather than to jump from zero]]></description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>1</maximum></constraints>
    </double>
    <double>
      <name>perturbedStartAmplitude</name>
      <label>Perturbed-start amplitude</label>
      <longflag>perturbedStartAmplitude</longflag>
      <description><![CDATA[Largest component of a random starting flow, pixels]]></description>
      <default>4</default>
      <constraints><minimum>0</minimum><maximum>64</maximum></constraints>
    </double>
    <double>
      <name>warpFlowWeight</name>
      <label>Warp-pair flow weight</label>
      <longflag>warpFlowWeight</longflag>
      <description><![CDATA[Weight of RAFT's L1 sequence loss between the flow estimated on a warp pair and the warp that made it. 0 disables it]]></description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>100</maximum></constraints>
    </double>
    <double>
      <name>warpPairAmplitude</name>
      <label>Warp-pair amplitude</label>
      <longflag>warpPairAmplitude</longflag>
      <description><![CDATA[Largest component of the random smooth warp of a warp pair, pixels]]></description>
      <default>12</default>
      <constraints><minimum>0</minimum><maximum>64</maximum></constraints>
    </double>
    <double>
      <name>warpPairMinimumAmplitude</name>
      <label>Warp-pair minimum amplitude</label>
      <longflag>warpPairMinimumAmplitude</longflag>
      <description><![CDATA[When positive, each warp pair's amplitude is drawn log-uniformly between this and --warpPairAmplitude, so that sub-pixel motions are as frequent as large ones; 0 keeps every pair at --warpPairAmplitude. Pixels]]></description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>64</maximum></constraints>
    </double>
    <double>
      <name>warpPairWarmStartFraction</name>
      <label>Warp-pair warm-start fraction</label>
      <longflag>warpPairWarmStartFraction</longflag>
      <description><![CDATA[Share of warp-pair batches refined from the known warp plus a random smooth error of up to --perturbedStartAmplitude, as a sequence's warm start from the previous frame is]]></description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>1</maximum></constraints>
    </double>
    <double>
      <name>warpPairSpeckle</name>
      <label>Warp-pair speckle</label>
      <longflag>warpPairSpeckle</longflag>
      <description><![CDATA[Standard deviation of the multiplicative noise of each image of a warp pair, standing in for the speckle decorrelation of real motion]]></description>
      <default>0.25</default>
      <constraints><minimum>0</minimum><maximum>2</maximum></constraints>
    </double>
    <integer>
      <name>seed</name>
      <label>Seed</label>
      <longflag>seed</longflag>
      <description><![CDATA[Seed of weights, sampling and augmentation]]></description>
      <default>1</default>
      <constraints><minimum>0</minimum></constraints>
    </integer>
    <integer>
      <name>threads</name>
      <label>Threads</label>
      <longflag>threads</longflag>
      <description><![CDATA[LibTorch threads; 0 uses every core]]></description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>256</maximum></constraints>
    </integer>
    <string-enumeration>
      <name>device</name>
      <label>Device</label>
      <longflag>device</longflag>
      <description><![CDATA[Where the network trains: cpu, or cuda (the CUDA device of the local rank, where LibTorch has CUDA)]]></description>
      <default>cpu</default>
      <element>cpu</element>
      <element>cuda</element>
    </string-enumeration>
  </parameters>
  <parameters advanced="true">
    <label>Distributed</label>
    <description><![CDATA[Data-parallel training on LibTorch's c10d (Gloo); each flag overrides the torchrun variable named]]></description>
    <string>
      <name>masterAddress</name>
      <label>Master address</label>
      <longflag>masterAddress</longflag>
      <description><![CDATA[Host of rank 0, which serves the rendezvous (MASTER_ADDR; 127.0.0.1 if unset)]]></description>
    </string>
    <integer>
      <name>masterPort</name>
      <label>Master port</label>
      <longflag>masterPort</longflag>
      <description><![CDATA[TCP port of the rendezvous (MASTER_PORT; 29500 if unset)]]></description>
      <constraints><minimum>1</minimum><maximum>65535</maximum></constraints>
    </integer>
    <integer>
      <name>worldSize</name>
      <label>World size</label>
      <longflag>worldSize</longflag>
      <description><![CDATA[Processes in the run (WORLD_SIZE; 1, a single process, if unset)]]></description>
      <constraints><minimum>1</minimum><maximum>4096</maximum></constraints>
    </integer>
    <integer>
      <name>rank</name>
      <label>Rank</label>
      <longflag>rank</longflag>
      <description><![CDATA[This process's rank, 0 to the world size - 1 (RANK)]]></description>
      <constraints><minimum>0</minimum><maximum>4095</maximum></constraints>
    </integer>
    <integer>
      <name>localRank</name>
      <label>Local rank</label>
      <longflag>localRank</longflag>
      <description><![CDATA[This process's rank on its machine, which picks its CUDA device (LOCAL_RANK)]]></description>
      <constraints><minimum>0</minimum><maximum>4095</maximum></constraints>
    </integer>
    <integer>
      <name>distributedTimeout</name>
      <label>Distributed timeout</label>
      <longflag>distributedTimeout</longflag>
      <description><![CDATA[Seconds a rank waits for its peers, at the rendezvous and at every gradient all-reduce, before it stops with an error]]></description>
      <default>300</default>
      <constraints><minimum>1</minimum><maximum>86400</maximum></constraints>
    </integer>
  </parameters>
  <parameters advanced="true">
    <label>Validation and checkpoints</label>
    <description><![CDATA[Held-out simulated pairs, checkpoints and the log]]></description>
    <integer>
      <name>validationInterval</name>
      <label>Validation interval</label>
      <longflag>validationInterval</longflag>
      <description><![CDATA[Steps between validation end-point errors (0 disables)]]></description>
      <default>100</default>
      <constraints><minimum>0</minimum></constraints>
    </integer>
    <integer>
      <name>validationPairs</name>
      <label>Validation pairs</label>
      <longflag>validationPairs</longflag>
      <description><![CDATA[Held-out simulated pairs (seeds 1..N, never used in training)]]></description>
      <default>8</default>
      <constraints><minimum>1</minimum><maximum>1000</maximum></constraints>
    </integer>
    <directory>
      <name>checkpointDirectory</name>
      <label>Checkpoint folder</label>
      <longflag>checkpointDirectory</longflag>
      <channel>output</channel>
      <description><![CDATA[Folder for checkpoints (model, optimiser, sampler state); needed by --resume]]></description>
    </directory>
    <integer>
      <name>checkpointInterval</name>
      <label>Checkpoint interval</label>
      <longflag>checkpointInterval</longflag>
      <description><![CDATA[Steps between checkpoints]]></description>
      <default>100</default>
      <constraints><minimum>1</minimum></constraints>
    </integer>
    <boolean>
      <name>resume</name>
      <label>Resume</label>
      <longflag>resume</longflag>
      <description><![CDATA[Continue from the checkpoint in --checkpointDirectory if there is one]]></description>
      <default>false</default>
    </boolean>
    <file fileExtensions=".csv">
      <name>log</name>
      <label>Log</label>
      <longflag>log</longflag>
      <channel>output</channel>
      <description><![CDATA[CSV with loss, learning rate and validation end-point error per step]]></description>
    </file>
    <file fileExtensions=".png">
      <name>trainingPlot</name>
      <label>Training plot</label>
      <longflag>trainingPlot</longflag>
      <channel>output</channel>
      <description><![CDATA[PNG of the loss and the validation end-point error over the steps of --log]]></description>
    </file>
  </parameters>
  <parameters advanced="true">
    <label>Experimental</label>
    <description><![CDATA[Terms kept for the runs that used them (Docs/Training.md); they are not part of the current recipe.]]></description>
    <double>
      <name>featureMatchingWeight</name>
      <label>Feature-matching weight</label>
      <longflag>featureMatchingWeight</longflag>
      <description><![CDATA[Weight of a contrastive term on warp pairs that trains the encoder's feature correlation to peak at the known match. 0 disables it.]]></description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>100</maximum></constraints>
    </double>
  </parameters>
  <parameters>
    <label>Results</label>
    <description><![CDATA[Return values]]></description>
    <double>
      <name>validationEndPointError</name>
      <label>Validation EPE (px)</label>
      <channel>output</channel>
      <description><![CDATA[Mean end-point error on the validation pairs after training, pixels]]></description>
    </double>
    <integer>
      <name>completedSteps</name>
      <label>Completed steps</label>
      <channel>output</channel>
      <description><![CDATA[Optimisation steps done]]></description>
    </integer>
  </parameters>
</executable>
