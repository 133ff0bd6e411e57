## evalfis_batch(dir, count): Octave's fuzzy-logic-toolkit evaluates the cross-check cases that
## tests/interop/octave_crosscheck_test.cc wrote: for k = 1..count it reads <dir>/case<k>.fis
## with readfis, the input matrix <dir>/case<k>_x.txt (one point per row, blank-separated) and
## writes evalfis's outputs, one per line with 17 significant digits, to <dir>/case<k>_y.txt.
## The toolkit's (old) argument order is evalfis(x, fis). Any error exits non-zero with its
## message, naming the case.
function evalfis_batch(dir, count)
  pkg load fuzzy-logic-toolkit
  for k = 1:count
    name = sprintf("%s/case%d", dir, k);
    try
      fis = readfis([name ".fis"]);
      x = dlmread([name "_x.txt"], " ");
      y = evalfis(x, fis);
      fid = fopen([name "_y.txt"], "w");
      fprintf(fid, "%.17g\n", y);
      fclose(fid);
    catch err
      fprintf(stderr, "evalfis_batch: case %d: %s\n", k, err.message);
      exit(1);
    end_try_catch
  endfor
endfunction
