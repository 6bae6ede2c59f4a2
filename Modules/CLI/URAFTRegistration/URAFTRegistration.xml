<?xml version="1.0" encoding="utf-8"?>
<executable>
  <category>Registration.U-RAFT</category>
  <title>U-RAFT Deformable Registration</title>
  <description><![CDATA[Deformable registration of two 2-D ultrasound frames for respiratory motion compensation. Computes the displacement field u on the fixed image's grid, in mm, such that fixed(x) ~ moving(x + u(x)), with the U-RAFT network or with one of the classical demons baselines of ITK (Thirion, symmetric forces, diffeomorphic), and optionally the moving image warped onto the fixed one.]]></description>
  <version>0.1.0</version>
  <documentation-url>https://example.org/uraft/modules/URAFTRegistration</documentation-url>
  <license>BSD-3-Clause</license>
  <contributor>U-RAFT project</contributor>
  <acknowledgements><![CDATA[Built on the Insight Toolkit (ITK) demons registration filters; the network follows RAFT (Teed and Deng, 2020).]]></acknowledgements>

  <parameters>
    <label>IO</label>
    <description><![CDATA[Input frames, output field and warped image.]]></description>
    <image type="scalar">
      <name>fixedVolume</name>
      <label>Fixed image</label>
      <description><![CDATA[Reference frame (2-D, or 3-D with one slice). Its grid is the grid of the outputs. NaN or infinite pixels, in either frame, count as background (the smallest finite value).]]></description>
      <channel>input</channel>
      <longflag>fixedVolume</longflag>
    </image>
    <image type="scalar">
      <name>movingVolume</name>
      <label>Moving image</label>
      <description><![CDATA[Frame to register to the fixed one; resampled onto the fixed grid first when it lies on another.]]></description>
      <channel>input</channel>
      <longflag>movingVolume</longflag>
    </image>
    <transform type="nonlinear" reference="fixedVolume" fileExtensions=".h5,.hdf5,.mha,.mhd,.nrrd,.nii,.nii.gz">
      <name>outputDisplacementFieldVolume</name>
      <label>Output displacement field</label>
      <description><![CDATA[Displacement field on the fixed grid in mm (ITK convention, fixed(x) ~ moving(x + u(x))): .h5 writes an ITK displacement-field transform, .mha/.nrrd/.nii.gz a 2-component vector image.]]></description>
      <channel>output</channel>
      <longflag>outputDisplacementFieldVolume</longflag>
    </transform>
    <image type="scalar" fileExtensions=".mha,.mhd,.nrrd,.nii,.nii.gz,.png,.jpg,.jpeg">
      <name>outputVolume</name>
      <label>Output warped image</label>
      <description><![CDATA[The moving image warped onto the fixed one with the field (linear interpolation, 0 outside). Optional.]]></description>
      <channel>output</channel>
      <longflag>outputVolume</longflag>
    </image>
    <image type="scalar" fileExtensions=".mha,.mhd,.nrrd,.nii,.nii.gz">
      <name>outputConfidenceVolume</name>
      <label>Output confidence</label>
      <description><![CDATA[The field's per-pixel confidence in [0, 1] on the fixed grid, exp(-b) of the end-point error b (pixels) that the confidence model expects from the field, a registration of the swapped pair and the images; costs a second registration. Optional.]]></description>
      <channel>output</channel>
      <longflag>outputConfidenceVolume</longflag>
    </image>
    <file fileExtensions=".pt">
      <name>confidenceModel</name>
      <label>Confidence model</label>
      <description><![CDATA[The confidence model that estimates the confidence (URAFTTrainConfidence); default: the shipped one.]]></description>
      <channel>input</channel>
      <longflag>confidenceModel</longflag>
    </file>
    <double>
      <name>meanDisplacement</name>
      <label>Mean displacement (mm)</label>
      <description><![CDATA[Mean magnitude of the computed displacement field.]]></description>
      <channel>output</channel>
    </double>
    <double>
      <name>nccBefore</name>
      <label>NCC before registration</label>
      <description><![CDATA[Normalized cross-correlation of the fixed image and the moving image resampled onto its grid.]]></description>
      <channel>output</channel>
    </double>
    <double>
      <name>meanConfidence</name>
      <label>Mean confidence</label>
      <description><![CDATA[Mean of the confidence over the fixed image, when --outputConfidenceVolume is given.]]></description>
      <channel>output</channel>
    </double>
    <double>
      <name>ncc</name>
      <label>NCC after registration</label>
      <description><![CDATA[Normalized cross-correlation of the fixed image and the warped moving image.]]></description>
      <channel>output</channel>
    </double>
    <double>
      <name>foldingPercentage</name>
      <label>Folding (%)</label>
      <description><![CDATA[Percentage of pixels where the Jacobian determinant of the transform is not positive.]]></description>
      <channel>output</channel>
    </double>
  </parameters>

  <parameters>
    <label>Method</label>
    <description><![CDATA[Registration method and its model.]]></description>
    <string-enumeration>
      <name>registrationMethod</name>
      <label>Method</label>
      <description><![CDATA[uraft: the U-RAFT network (the shipped model, or --model); demons, symmetricDemons, diffeomorphicDemons: ITK's demons with Thirion, symmetric or diffeomorphic forces; dis and farneback: OpenCV's optical flows; elastix: an elastix B-spline registration, where elastix is installed.]]></description>
      <longflag>registrationMethod</longflag>
      <default>uraft</default>
      <element>uraft</element>
      <element>demons</element>
      <element>symmetricDemons</element>
      <element>diffeomorphicDemons</element>
      <element>dis</element>
      <element>farneback</element>
      <element>elastix</element>
    </string-enumeration>
    <file fileExtensions=".pt">
      <name>model</name>
      <label>Network model</label>
      <description><![CDATA[U-RAFT model file written by URAFTTrain (uraft method only); empty uses the model shipped with the project.]]></description>
      <channel>input</channel>
      <longflag>model</longflag>
    </file>
    <integer>
      <name>iterations</name>
      <label>Iterations</label>
      <description><![CDATA[Iterations: for uraft, refinement steps of the network's update operator; for the demons, at each pyramid level; 0 uses the method's default (uraft: the model's, 1 for the shipped model; demons: 50, 30, 20 from coarse to fine).]]></description>
      <longflag>iterations</longflag>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>10000</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <boolean>
      <name>skipZeroMotionCalibration</name>
      <label>Skip the zero-motion calibration</label>
      <description><![CDATA[uraft: do not subtract the network's estimate for the fixed image registered to itself. That calibration removes the steady sub-pixel shift a trained network reports for a still pair, at the cost of one extra run of the network's update iterations per registration.]]></description>
      <longflag>skipZeroMotionCalibration</longflag>
      <default>false</default>
    </boolean>
    <boolean>
      <name>skipFineUpdate</name>
      <label>Skip the fine update</label>
      <description><![CDATA[uraft: do not run the model's fine update, a learned correction of the network's field at the images' own resolution; with --fieldRefinement auto, dense inverse search refines the field instead, and with none the automatic network scale and residual passes are those of the network alone.]]></description>
      <longflag>skipFineUpdate</longflag>
      <default>false</default>
    </boolean>
    <string-enumeration>
      <name>fieldRefinement</name>
      <label>Field refinement</label>
      <description><![CDATA[uraft: how the network's field, estimated at 1/8 resolution, is refined at full resolution. auto (the default) runs the model's fine update, a learned correction at the images' own resolution, where the model has one and the network sees the images at half resolution or less (by default, images of at least 128 pixels on their shorter side), and dis otherwise; dis runs OpenCV's dense inverse search started from the network's field; none keeps the network's field, with the model's fine update where it has one.]]></description>
      <longflag>fieldRefinement</longflag>
      <default>auto</default>
      <element>auto</element>
      <element>dis</element>
      <element>none</element>
    </string-enumeration>
    <string-enumeration>
      <name>disPreset</name>
      <label>DIS preset</label>
      <description><![CDATA[uraft, where dense inverse search refines (--fieldRefinement dis, or auto for a model without a fine update): OpenCV's preset of dense inverse search, run with 8 gradient-descent iterations per patch. medium (the default) searches down to 1/2 resolution; fast and ultrafast stop at 1/4 resolution and skip or shorten the variational step, trading accuracy for speed.]]></description>
      <longflag>disPreset</longflag>
      <default>medium</default>
      <element>medium</element>
      <element>fast</element>
      <element>ultrafast</element>
    </string-enumeration>
  </parameters>

  <parameters advanced="true">
    <label>Advanced</label>
    <description><![CDATA[Regularization and computation.]]></description>
    <double>
      <name>fieldSmoothingSigma</name>
      <label>Field smoothing (pixels)</label>
      <description><![CDATA[Demons: standard deviation of the Gaussian smoothing of the field after each iteration, in pixels of each pyramid level; 0 turns it off.]]></description>
      <longflag>fieldSmoothingSigma</longflag>
      <default>2.0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>20</maximum>
        <step>0.1</step>
      </constraints>
    </double>
    <double>
      <name>speckleSmoothingSigma</name>
      <label>Speckle smoothing (pixels)</label>
      <description><![CDATA[Demons: standard deviation of the Gaussian pre-smoothing of both images, in pixels; 0 turns it off.]]></description>
      <longflag>speckleSmoothingSigma</longflag>
      <default>1.0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>10</maximum>
        <step>0.1</step>
      </constraints>
    </double>
    <integer>
      <name>threads</name>
      <label>Threads</label>
      <description><![CDATA[Number of threads; 0 uses all cores.]]></description>
      <longflag>threads</longflag>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>1024</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <double>
      <name>networkScale</name>
      <label>Network scale</label>
      <description><![CDATA[uraft: the fraction of the images' resolution at which the network runs; its field is interpolated back and refined at full resolution. 0 (the default) is one half where a refinement or the model's fine update follows, and full resolution for the network alone.]]></description>
      <longflag>networkScale</longflag>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>1</maximum>
        <step>0.05</step>
      </constraints>
    </double>
    <integer>
      <name>residualPasses</name>
      <label>Residual passes</label>
      <description><![CDATA[uraft: passes of the network on what its field leaves: the moving image is warped by the field so far, and the network, seeing both images at twice their resolution, registers the rest, which is composed with the field. -1 (the default) is two for the network alone and none with a refinement: the passes make the network's own field more accurate, at one network run each, where no refinement follows. A model with a fine update runs it instead, at a fraction of their cost.]]></description>
      <longflag>residualPasses</longflag>
      <default>-1</default>
      <constraints>
        <minimum>-1</minimum>
        <maximum>8</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <string-enumeration>
      <name>precision</name>
      <label>Precision</label>
      <description><![CDATA[Arithmetic of the uraft network: auto (bfloat16 on a CPU that computes it natively, float32 elsewhere), float32 or bfloat16.]]></description>
      <longflag>precision</longflag>
      <default>auto</default>
      <element>auto</element>
      <element>float32</element>
      <element>bfloat16</element>
    </string-enumeration>
    <string-enumeration>
      <name>device</name>
      <label>Device</label>
      <description><![CDATA[Where the uraft network runs: cpu, or cuda where LibTorch was built with CUDA.]]></description>
      <longflag>device</longflag>
      <default>cpu</default>
      <element>cpu</element>
      <element>cuda</element>
    </string-enumeration>
  </parameters>
</executable>
