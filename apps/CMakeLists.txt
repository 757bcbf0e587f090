# SPDX-License-Identifier: MIT
# Applications installed with the nodekit.
add_subdirectory(osgtrilinear_edit)
add_subdirectory(osgtrilinear_info)
