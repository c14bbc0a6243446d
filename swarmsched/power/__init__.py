"""swarmsched.power"""
