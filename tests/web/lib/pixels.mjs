// Reads a PNG screenshot's pixels inside the browser (decode with an <img>, draw on a 2-D
// canvas, getImageData), so the test needs no PNG decoder: how many distinct colours, and how
// many pixels lie near each of some target colours.
export async function analysePng(page, png, targets = []) {
  return page.evaluate(async ({ b64, targets }) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width;
    c.height = img.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(img, 0, 0);
    const { data } = ctx.getImageData(0, 0, c.width, c.height);
    const colours = new Set();
    const near = targets.map(() => 0);
    const rgb = targets.map((hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16)));
    for (let i = 0; i < data.length; i += 4) {
      colours.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
      for (let t = 0; t < rgb.length; t++) {
        const d = Math.abs(data[i] - rgb[t][0]) + Math.abs(data[i + 1] - rgb[t][1]) + Math.abs(data[i + 2] - rgb[t][2]);
        if (d <= 30) near[t]++;
      }
    }
    return { width: c.width, height: c.height, distinctColours: colours.size, near };
  }, { b64: png.toString('base64'), targets });
}
