"""The runnable problems behind the ``aerotraj`` console command and the scripts in ``problems/``."""
