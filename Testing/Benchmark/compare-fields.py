# Mean ||u_true - u_est|| and the share of the true motion removed, over every 4th frame of two displacement-field
# sequences (uncompressed MetaImage, as RespiratoryMotionCompensation and SimulateRespiratoryUltrasound write them):
#   python3 Testing/Benchmark/compare-fields.py estimated.mha truth.mha
import array, math, sys
def read(path):
    data = open(path, 'rb').read()
    end = data.index(b'ElementDataFile = LOCAL\n') + len(b'ElementDataFile = LOCAL\n')
    header = dict(line.split(' = ', 1) for line in data[:end].decode().splitlines() if ' = ' in line)
    size = [int(v) for v in header['DimSize'].split()]
    values = array.array('f'); values.frombytes(data[end:])
    return size, values
size, estimated = read(sys.argv[1]); _, truth = read(sys.argv[2])
pixels = size[0] * size[1]
error = motion = 0.0; frames = 0
for k in range(0, size[2], 4):
    base = 2 * pixels * k
    e = m = 0.0
    for i in range(base, base + 2 * pixels, 2):
        tx, ty = truth[i], truth[i + 1]
        e += math.hypot(tx - estimated[i], ty - estimated[i + 1]); m += math.hypot(tx, ty)
    error += e / pixels; motion += m / pixels; frames += 1
print("mean error %.4f mm, true motion %.4f mm, removed %.1f %%" % (error / frames, motion / frames, 100 * (1 - error / motion)))
