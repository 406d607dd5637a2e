/* Sets the two attributes that name the source revision of the binary that wrote a
 * run file (/h5md/creator version, /parameters git_sha) to "REVISION", so that
 * h5diff can compare the files of two builds of different revisions
 * (bench/bitwise_vs_reference.sh). h5diff 1.10 cannot exclude attributes. */
#include <hdf5.h>
#include <stdio.h>
#include <string.h>

static int set_text(hid_t file, const char* object, const char* name, const char* text) {
  if (H5Aexists_by_name(file, object, name, H5P_DEFAULT) <= 0) return 0;
  if (H5Adelete_by_name(file, object, name, H5P_DEFAULT) < 0) return -1;
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, strlen(text) + 1);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t group = H5Oopen(file, object, H5P_DEFAULT);
  const hid_t attribute = H5Acreate2(group, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t status = attribute < 0 ? -1 : H5Awrite(attribute, type, text);
  if (attribute >= 0) H5Aclose(attribute);
  H5Oclose(group);
  H5Sclose(space);
  H5Tclose(type);
  return status < 0 ? -1 : 0;
}

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const hid_t file = H5Fopen(argv[i], H5F_ACC_RDWR, H5P_DEFAULT);
    if (file < 0 || set_text(file, "/h5md/creator", "version", "REVISION") < 0 ||
        set_text(file, "/parameters", "git_sha", "REVISION") < 0) {
      fprintf(stderr, "normalise_revision: %s: cannot rewrite the revision attributes\n", argv[i]);
      return 1;
    }
    H5Fclose(file);
  }
  return 0;
}
