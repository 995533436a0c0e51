# The package's minimal anchored fixes to LIGGGHTS 3.8.0's sources.  Each
# names its anchor text in the pristine source; a missing anchor stops the
# configure (see meltable_fix in LiggghtsStage.cmake).  One fix per file.

# 1. utils.h (gcc 12): static_cast of a temporary ostringstream to a
#    non-const reference is rejected by current libstdc++; use a named local
#    stream.
meltable_fix(utils.h "int_to_string temporary stream"
  "return static_cast< std::ostringstream & >(( std::ostringstream() << std::dec << a ) ).str();"
  "std::ostringstream stream; stream << std::dec << a; return stream.str();")

# 2. finish.cpp (gcc 12): an ordered comparison of a pointer with 0; it means
#    non-null.
meltable_fix(finish.cpp "numneigh pointer test"
  "if (neighbor->lists[m]->numneigh > 0) {"
  "if (neighbor->lists[m]->numneigh != NULL) {")

# 3. domain.cpp (triclinic boxes): the Domain constructor starts the box
#    lengths in lamda units at 0.0; they are 1.0 and 0.5 (as in LAMMPS).
#    Comm::setup divides by prd_lamda in a triclinic box, so with 0.0 no
#    ghost atoms are made, periodic neighbours never interact and atoms are
#    lost (the periodic shear cell, fix shear/periodic/spring).
meltable_fix(domain.cpp "triclinic lamda box lengths"
  "prd_lamda[0] = prd_lamda[1] = prd_lamda[2] = 0.0;\n    prd_half_lamda[0] = prd_half_lamda[1] = prd_half_lamda[2] = 0.0;"
  "prd_lamda[0] = prd_lamda[1] = prd_lamda[2] = 1.0;\n    prd_half_lamda[0] = prd_half_lamda[1] = prd_half_lamda[2] = 0.5;")

# 4. write_restart.cpp (a full disk): the single restart file is closed
#    without a check, so a disk that fills while it is written leaves a
#    short file and the run goes on as if it were whole.  Check the stream
#    and the close, and stop with an error that names the file.
meltable_fix(write_restart.cpp "checked close of the restart file"
  "      }\n      fclose(fp);\n"
  "      }\n      if (ferror(fp) | fclose(fp)) {\n        char str[512];\n        snprintf(str,sizeof(str),\"Cannot write restart file %s: the disk is full or the file cannot be written\",file);\n        error->one(FLERR,str);\n      }\n")

# 5. error.cpp (errors of one rank): Error::one prints to the screen without
#    a flush and aborts, so with the screen sent to a file (every sweep point,
#    every deck test) the message is lost, and a rank without a screen says
#    nothing.  Flush it, say it on stderr where there is no screen, and put it
#    in the log file too.
meltable_fix(error.cpp "error of one rank reaches the log"
  "  MPI_Abort(world,1);\n}\n"
  "  if (screen) fflush(screen);\n  else fprintf(stderr,\"ERROR on proc %d: %s (%s:%d)\\n\",me,str,file,line);\n  if (logfile) {\n    fprintf(logfile,\"ERROR on proc %d: %s (%s:%d)\\n\",me,str,file,line);\n    fflush(logfile);\n  }\n  MPI_Abort(world,1);\n}\n")
